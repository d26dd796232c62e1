#include "common/dds/security.h"

#include <filesystem>

namespace cfsnav::dds {
namespace {

namespace fs = std::filesystem;

std::string Replace(std::string path, const std::string& identity) {
  static const std::string kPlaceholder = "{identity}";
  for (std::size_t at; (at = path.find(kPlaceholder)) != std::string::npos;)
    path.replace(at, kPlaceholder.size(), identity);
  return path;
}

// The file of `field`: as given (placeholder replaced), else certs_dir's layout; it must exist.
Expected<std::string> File(const std::string& field, const std::string& given, const fs::path& layout,
                           const std::string& identity) {
  const std::string path = given.empty() ? layout.string() : Replace(given, identity);
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) {
    return InvalidArgument(
        "transport.security." + field + " = \"" + path + "\": no such file" +
        (given.empty() ? " (the default of security.certs_dir; make one with deploy/make-certs.sh)" : ""));
  }
  return "file:" + fs::absolute(path).string();
}

}  // namespace

const char* DefaultSecurityPluginDir() { return CFSNAV_DDS_SECURITY_PLUGIN_DIR; }

Expected<Properties> SecurityProperties(const config::SecurityConfig& s, const std::string& role_identity) {
  if (!s.enabled()) return Properties{};
  const std::string identity = s.identity().empty() ? role_identity : s.identity();
  if (identity.empty())
    return InvalidArgument("transport.security.identity is empty and this process has no role identity");
  const fs::path dir = s.certs_dir(), own = dir / identity;
  Properties p;
  const auto add_file = [&](const std::string& property, const std::string& field, const std::string& given,
                            const fs::path& layout) -> Status {
    CFSNAV_ASSIGN_OR_RETURN(std::string uri, File(field, given, layout, identity));
    p.emplace_back(property, std::move(uri));
    return Status::Ok();
  };
  CFSNAV_RETURN_IF_ERROR(add_file("dds.sec.auth.identity_ca", "identity_ca", s.identity_ca(), dir / "ca.pem"));
  CFSNAV_RETURN_IF_ERROR(add_file("dds.sec.auth.identity_certificate", "identity_certificate", s.identity_certificate(),
                                  own / "cert.pem"));
  CFSNAV_RETURN_IF_ERROR(add_file("dds.sec.auth.private_key", "private_key", s.private_key(), own / "key.pem"));
  CFSNAV_RETURN_IF_ERROR(
      add_file("dds.sec.access.permissions_ca", "permissions_ca", s.permissions_ca(), dir / "ca.pem"));
  CFSNAV_RETURN_IF_ERROR(add_file("dds.sec.access.governance", "governance", s.governance(), dir / "governance.p7s"));
  CFSNAV_RETURN_IF_ERROR(
      add_file("dds.sec.access.permissions", "permissions", s.permissions(), own / "permissions.p7s"));

  const fs::path plugins = s.plugin_dir().empty() ? fs::path(DefaultSecurityPluginDir()) : fs::path(s.plugin_dir());
  // Cyclone's plugin names, and the entry points each exports.
  const struct {
    const char* kind;
    const char* library;
    const char* init;
    const char* finalize;
  } kPlugins[] = {{"auth", "dds_security_auth", "init_authentication", "finalize_authentication"},
                  {"access", "dds_security_ac", "init_access_control", "finalize_access_control"},
                  {"crypto", "dds_security_crypto", "init_crypto", "finalize_crypto"}};
  for (const auto& plugin : kPlugins) {
    const fs::path library = plugins / ("lib" + std::string(plugin.library) + ".so");
    std::error_code ec;
    if (!fs::is_regular_file(library, ec)) {
      return InvalidArgument("transport.security.plugin_dir = \"" + plugins.string() + "\": no " +
                             library.filename().string() +
                             " there (Debian's libddsc0debian ships Cyclone's security plugins)");
    }
    const std::string prefix = std::string("dds.sec.") + plugin.kind + ".library.";
    p.emplace_back(prefix + "path", library.string());
    p.emplace_back(prefix + "init", plugin.init);
    p.emplace_back(prefix + "finalize", plugin.finalize);
  }
  return p;
}

}  // namespace cfsnav::dds
