#include "learner/replay/replay_files.h"

#include <zlib.h>

#include <cstring>

#include "common/util/crc32.h"

namespace cfsnav::learner::replay {
namespace {

namespace pb = cfsnav::replay;

constexpr std::size_t kHeaderBytes = 8 + 8 + 8 + 4;
constexpr char kSegmentMagic[] = "CFSNVSEG";
constexpr char kManifestMagic[] = "CFSNVMAN";
// Nothing the learner writes comes near this; a header that claims more is corrupt.
constexpr uint64_t kMaxMessageBytes = uint64_t{1} << 31;

const char* Magic(FileKind kind) { return kind == FileKind::kSegment ? kSegmentMagic : kManifestMagic; }

void PutU64(char* out, uint64_t v) {
  for (int i = 0; i < 8; ++i) out[i] = static_cast<char>((v >> (8 * i)) & 0xff);
}
uint64_t GetU64(const char* in) {
  uint64_t v = 0;
  for (int i = 0; i < 8; ++i) v |= static_cast<uint64_t>(static_cast<uint8_t>(in[i])) << (8 * i);
  return v;
}

uint32_t HeaderAndBodyCrc(std::string_view bytes) {
  const uint32_t head = Crc32(std::as_bytes(std::span(bytes.data(), 24)));
  return Crc32(std::as_bytes(std::span(bytes.data() + kHeaderBytes, bytes.size() - kHeaderBytes)), head);
}

std::string Seal(FileKind kind, const std::string& message) {
  uLongf compressed_bytes = compressBound(static_cast<uLong>(message.size()));
  std::string out(kHeaderBytes + compressed_bytes, '\0');
  // Level 1: depth frames compress 3-6x at it, and the persister keeps up with ingest.
  compress2(reinterpret_cast<Bytef*>(out.data() + kHeaderBytes), &compressed_bytes,
            reinterpret_cast<const Bytef*>(message.data()), static_cast<uLong>(message.size()), 1);
  out.resize(kHeaderBytes + compressed_bytes);
  std::memcpy(out.data(), Magic(kind), 8);
  PutU64(out.data() + 8, message.size());
  PutU64(out.data() + 16, compressed_bytes);
  const uint32_t crc = HeaderAndBodyCrc(out);
  for (int i = 0; i < 4; ++i) out[24 + i] = static_cast<char>((crc >> (8 * i)) & 0xff);
  return out;
}

Expected<std::string> Unseal(FileKind kind, std::string_view bytes, const std::string& name) {
  CFSNAV_RETURN_IF_ERROR(CheckSealed(kind, bytes, name));
  const uint64_t message_bytes = GetU64(bytes.data() + 8), compressed_bytes = GetU64(bytes.data() + 16);
  // zlib never expands more than about 1032:1.
  if (message_bytes > kMaxMessageBytes || message_bytes > compressed_bytes * 1032 + 64) {
    return DataLoss(name + ": the header's message size " + std::to_string(message_bytes) + " is impossible");
  }
  std::string message(message_bytes, '\0');
  uLongf out_bytes = static_cast<uLongf>(message_bytes);
  if (uncompress(reinterpret_cast<Bytef*>(message.data()), &out_bytes,
                 reinterpret_cast<const Bytef*>(bytes.data() + kHeaderBytes),
                 static_cast<uLong>(compressed_bytes)) != Z_OK ||
      out_bytes != message_bytes) {
    return DataLoss(name + ": does not decompress");
  }
  return message;
}

template <typename Message>
Expected<Message> Decode(FileKind kind, std::string_view bytes, const std::string& name) {
  CFSNAV_ASSIGN_OR_RETURN(const std::string message, Unseal(kind, bytes, name));
  Message m;
  if (!m.ParseFromString(message)) return DataLoss(name + ": does not parse");
  return m;
}

}  // namespace

Status CheckSealed(FileKind kind, std::string_view bytes, const std::string& name) {
  if (bytes.size() < kHeaderBytes) return DataLoss(name + ": truncated (" + std::to_string(bytes.size()) + " bytes)");
  if (std::memcmp(bytes.data(), Magic(kind), 8) != 0) {
    return DataLoss(name + ": not a replay " + (kind == FileKind::kSegment ? "segment" : "manifest"));
  }
  const uint64_t compressed_bytes = GetU64(bytes.data() + 16);
  if (compressed_bytes != bytes.size() - kHeaderBytes) {
    return DataLoss(name + ": truncated or overlong (" + std::to_string(bytes.size() - kHeaderBytes) +
                    " compressed bytes, the header says " + std::to_string(compressed_bytes) + ")");
  }
  if (SealedCrc(bytes) != HeaderAndBodyCrc(bytes)) return DataLoss(name + ": CRC mismatch (corrupt)");
  return Status::Ok();
}

uint32_t SealedCrc(std::string_view bytes) {
  if (bytes.size() < kHeaderBytes) return 0;
  uint32_t crc = 0;
  for (int i = 0; i < 4; ++i) crc |= static_cast<uint32_t>(static_cast<uint8_t>(bytes[24 + i])) << (8 * i);
  return crc;
}

std::string EncodeSegment(const pb::Segment& segment) { return Seal(FileKind::kSegment, segment.SerializeAsString()); }

std::string EncodeManifest(const pb::Manifest& manifest) {
  return Seal(FileKind::kManifest, manifest.SerializeAsString());
}

Expected<pb::Segment> DecodeSegment(std::string_view bytes, const std::string& name) {
  return Decode<pb::Segment>(FileKind::kSegment, bytes, name);
}

Expected<pb::Manifest> DecodeManifest(std::string_view bytes, const std::string& name) {
  return Decode<pb::Manifest>(FileKind::kManifest, bytes, name);
}

pb::Segment SegmentFromChunk(uint64_t id, std::size_t frame_bytes, int stack_frames, const ReplayChunk& c) {
  pb::Segment s;
  s.set_id(id);
  s.set_frame_bytes(static_cast<uint32_t>(frame_bytes));
  s.set_stack_frames(static_cast<uint32_t>(stack_frames));
  s.mutable_frame_ids()->Add(c.frame_ids.begin(), c.frame_ids.end());
  s.set_frames(std::string(c.frames.begin(), c.frames.end()));
  s.set_first_seq(c.first_seq);
  s.mutable_transition_frame_ids()->Add(c.transition_frame_ids.begin(), c.transition_frame_ids.end());
  s.mutable_vec()->Add(c.vec.begin(), c.vec.end());
  s.mutable_next_vec()->Add(c.next_vec.begin(), c.next_vec.end());
  s.mutable_action()->Add(c.action.begin(), c.action.end());
  s.mutable_reward()->Add(c.reward.begin(), c.reward.end());
  for (uint8_t t : c.terminal) s.add_terminal(t != 0);
  return s;
}

Expected<ReplayChunk> ChunkFromSegment(const pb::Segment& s, std::size_t frame_bytes, int stack_frames,
                                       const std::string& name) {
  if (s.frame_bytes() != frame_bytes || s.stack_frames() != static_cast<uint32_t>(stack_frames)) {
    return FailedPrecondition(name + ": frame_bytes " + std::to_string(s.frame_bytes()) + ", stack_frames " +
                              std::to_string(s.stack_frames()) + "; this config has " + std::to_string(frame_bytes) +
                              " and " + std::to_string(stack_frames));
  }
  const auto n = static_cast<std::size_t>(s.reward_size());
  const auto bad = [&](const char* field, std::size_t have, std::size_t need) {
    return DataLoss(name + ": " + field + " has " + std::to_string(have) + " values, need " + std::to_string(need));
  };
  if (s.frames().size() != static_cast<std::size_t>(s.frame_ids_size()) * frame_bytes) {
    return bad("frames", s.frames().size(), static_cast<std::size_t>(s.frame_ids_size()) * frame_bytes);
  }
  const std::size_t ids = static_cast<std::size_t>(stack_frames + 1);
  if (static_cast<std::size_t>(s.transition_frame_ids_size()) != n * ids) {
    return bad("transition_frame_ids", static_cast<std::size_t>(s.transition_frame_ids_size()), n * ids);
  }
  if (static_cast<std::size_t>(s.vec_size()) != n * obs::kVectorObsDim) {
    return bad("vec", static_cast<std::size_t>(s.vec_size()), n * obs::kVectorObsDim);
  }
  if (static_cast<std::size_t>(s.next_vec_size()) != n * obs::kVectorObsDim) {
    return bad("next_vec", static_cast<std::size_t>(s.next_vec_size()), n * obs::kVectorObsDim);
  }
  if (static_cast<std::size_t>(s.action_size()) != n * obs::kActionDim) {
    return bad("action", static_cast<std::size_t>(s.action_size()), n * obs::kActionDim);
  }
  if (static_cast<std::size_t>(s.terminal_size()) != n) return bad("terminal", s.terminal_size(), n);
  if (s.first_seq() < 0 || s.first_seq() > kMaxCount) {
    return DataLoss(name + ": first_seq " + std::to_string(s.first_seq()) + " is out of range");
  }
  for (int i = 0; i < s.frame_ids_size(); ++i) {
    if (s.frame_ids(i) == 0 || s.frame_ids(i) > kMaxCount || (i > 0 && s.frame_ids(i) <= s.frame_ids(i - 1))) {
      return DataLoss(name + ": frame_ids are not ascending, non-zero and in range at " + std::to_string(i));
    }
  }
  ReplayChunk c;
  c.frame_ids.assign(s.frame_ids().begin(), s.frame_ids().end());
  c.frames.assign(s.frames().begin(), s.frames().end());
  c.first_seq = s.first_seq();
  c.transition_frame_ids.assign(s.transition_frame_ids().begin(), s.transition_frame_ids().end());
  c.vec.assign(s.vec().begin(), s.vec().end());
  c.next_vec.assign(s.next_vec().begin(), s.next_vec().end());
  c.action.assign(s.action().begin(), s.action().end());
  c.reward.assign(s.reward().begin(), s.reward().end());
  for (bool t : s.terminal()) c.terminal.push_back(t ? 1 : 0);
  return c;
}

}  // namespace cfsnav::learner::replay
