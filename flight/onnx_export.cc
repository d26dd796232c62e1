#include "flight/onnx_export.h"

#include <functional>
#include <map>

#include <onnx/onnx.pb.h>
#include "common/nn/layer_norm.h"
#include "common/policy/policy.h"
#include "flight/policy_metadata.h"

namespace cfsnav::flight {
namespace {

// Builds one graph: constants as initializers, nodes in order, each output named after its
// node.
class GraphBuilder {
 public:
  explicit GraphBuilder(onnx::GraphProto* graph) : graph_(graph) {}

  std::string Constant(const std::string& name, const std::vector<int64_t>& dims, const std::vector<float>& values) {
    onnx::TensorProto* t = graph_->add_initializer();
    t->set_name(name);
    t->set_data_type(onnx::TensorProto::FLOAT);
    for (int64_t d : dims) t->add_dims(d);
    for (float v : values) t->add_float_data(v);
    return name;
  }

  std::string Node(const std::string& op, const std::vector<std::string>& inputs, const std::string& name,
                   const std::function<void(onnx::NodeProto*)>& attributes = nullptr) {
    onnx::NodeProto* n = graph_->add_node();
    n->set_op_type(op);
    n->set_name(name);
    for (const std::string& in : inputs) n->add_input(in);
    n->add_output(name);
    if (attributes) attributes(n);
    return name;
  }

  static void Ints(onnx::NodeProto* n, const std::string& name, const std::vector<int64_t>& values) {
    onnx::AttributeProto* a = n->add_attribute();
    a->set_name(name);
    a->set_type(onnx::AttributeProto::INTS);
    for (int64_t v : values) a->add_ints(v);
  }
  static void Int(onnx::NodeProto* n, const std::string& name, int64_t value) {
    onnx::AttributeProto* a = n->add_attribute();
    a->set_name(name);
    a->set_type(onnx::AttributeProto::INT);
    a->set_i(value);
  }

  // A float tensor input or output: `batch` rows, or a symbolic batch dimension "N" for 0.
  static void Value(onnx::ValueInfoProto* v, const std::string& name, int64_t batch, const std::vector<int64_t>& dims) {
    v->set_name(name);
    onnx::TypeProto::Tensor* t = v->mutable_type()->mutable_tensor_type();
    t->set_elem_type(onnx::TensorProto::FLOAT);
    onnx::TensorShapeProto* shape = t->mutable_shape();
    if (batch == 0) {
      shape->add_dim()->set_dim_param("N");
    } else {
      shape->add_dim()->set_dim_value(batch);
    }
    for (int64_t d : dims) shape->add_dim()->set_dim_value(d);
  }

  // x W + b for a Linear's weight [in, out] and bias [1, out], as Gemm with transB (W^T stored).
  std::string Linear(const std::string& x, const nn::Parameter& weight, const nn::Parameter& bias,
                     const std::string& name, int out_columns = -1) {
    const auto in = weight.value.rows();
    const auto out = out_columns < 0 ? weight.value.cols() : out_columns;
    std::vector<float> w(static_cast<std::size_t>(in * out)), b(static_cast<std::size_t>(out));
    for (Eigen::Index o = 0; o < out; ++o) {
      b[o] = static_cast<float>(bias.value(0, o));
      for (Eigen::Index i = 0; i < in; ++i) w[o * in + i] = static_cast<float>(weight.value(i, o));
    }
    return Gemm(x, w, b, in, out, name);
  }

  std::string Gemm(const std::string& x, const std::vector<float>& w_out_in, const std::vector<float>& b, int64_t in,
                   int64_t out, const std::string& name) {
    const std::string w = Constant(name + ".weight", {out, in}, w_out_in);
    const std::string bb = Constant(name + ".bias", {out}, b);
    return Node("Gemm", {x, w, bb}, name, [](onnx::NodeProto* n) { Int(n, "transB", 1); });
  }

  std::string Mask(const std::string& x, const std::vector<float>& mask, const std::string& name) {
    if (mask.empty()) return x;
    return Node("Mul", {x, Constant(name + ".mask", {static_cast<int64_t>(mask.size())}, mask)}, name);
  }

 private:
  onnx::GraphProto* graph_;
};

std::vector<float> Row(const nn::Parameter& p) {
  std::vector<float> out;
  for (Eigen::Index i = 0; i < p.value.size(); ++i) out.push_back(static_cast<float>(p.value.data()[i]));
  return out;
}

}  // namespace

Expected<std::string> OnnxModelBytes(PolicyRuntime& runtime, int batch) {
  if (batch < 0) return InvalidArgument("batch is " + std::to_string(batch) + ": 0 (dynamic) or more");
  policy::Policy& policy = runtime.policy();
  std::map<std::string, const nn::Parameter*> by_name;
  for (const nn::Parameter* p : policy.Parameters()) by_name[p->name] = p;
  const auto param = [&](const std::string& name) -> const nn::Parameter& { return *by_name.at(name); };
  const policy::PolicySpec& spec = policy.spec();
  const ObservationShape shape = runtime.shape();

  onnx::ModelProto model;
  model.set_ir_version(kOnnxIrVersion);
  model.set_producer_name("cfsnav-export");
  model.set_producer_version("1");
  model.set_doc_string("cfsnav's deterministic actor: depth (m), goal and velocity in the body frame -> command");
  onnx::OperatorSetIdProto* opset = model.add_opset_import();
  opset->set_domain("");
  opset->set_version(kOnnxOpset);
  for (const auto& [key, value] : ExportMetadata(runtime)) {
    onnx::StringStringEntryProto* e = model.add_metadata_props();
    e->set_key(key);
    e->set_value(value);
  }
  onnx::GraphProto* graph = model.mutable_graph();
  graph->set_name("cfsnav_policy");
  GraphBuilder g(graph);
  GraphBuilder::Value(graph->add_input(), "depth", batch, {shape.frames, shape.height, shape.width});
  GraphBuilder::Value(graph->add_input(), "goal", batch, {3});
  GraphBuilder::Value(graph->add_input(), "velocity", batch, {3});
  GraphBuilder::Value(graph->add_output(), "command", batch, {3});

  // The camera model's normalisation: (d - min) / (max - min), clipped to [0, 1].
  const obs::CameraModel& camera = runtime.camera();
  const float span = static_cast<float>(camera.max_range - camera.min_range);
  std::string x = g.Node("Mul", {"depth", g.Constant("depth_scale", {1}, {1.0f / span})}, "depth_scaled");
  x = g.Node("Add", {x, g.Constant("depth_offset", {1}, {static_cast<float>(-camera.min_range) / span})},
             "depth_shifted");
  // Clipped to [0, 1] as 1 - Relu(1 - Relu(x)): OpenCV 4.6 reads Clip only in its opset-6 form,
  // with the bounds as attributes, where opset 11 made them inputs.
  const std::string minus_one = g.Constant("minus_one", {1}, {-1.0f}), one = g.Constant("one", {1}, {1.0f});
  x = g.Node("Relu", {x}, "depth_above_zero");
  x = g.Node("Add", {g.Node("Mul", {x, minus_one}, "depth_negated"), one}, "depth_headroom");
  x = g.Node("Relu", {x}, "depth_headroom_above_zero");
  x = g.Node("Add", {g.Node("Mul", {x, minus_one}, "depth_headroom_negated"), one}, "frames");

  // The conv trunk: weight [9*C_in, C_out], row (kh*3 + kw)*C_in + c_in -> OIHW.
  for (int layer = 0; layer < spec.num_conv_layers; ++layer) {
    const std::string name = "encoder.conv" + std::to_string(layer);
    const nn::Parameter& w = param(name + ".weight");
    const int64_t c_out = w.value.cols(), c_in = w.value.rows() / 9;
    std::vector<float> oihw(static_cast<std::size_t>(c_out * c_in * 9));
    for (int64_t o = 0; o < c_out; ++o) {
      for (int64_t i = 0; i < c_in; ++i) {
        for (int64_t k = 0; k < 9; ++k) oihw[(o * c_in + i) * 9 + k] = static_cast<float>(w.value(k * c_in + i, o));
      }
    }
    const std::string weight = g.Constant(name + ".weight", {c_out, c_in, 3, 3}, oihw);
    const std::string bias = g.Constant(name + ".bias", {c_out}, Row(param(name + ".bias")));
    const int64_t stride = layer == 0 ? 2 : 1;
    x = g.Node("Conv", {x, weight, bias}, name, [&](onnx::NodeProto* n) {
      GraphBuilder::Ints(n, "kernel_shape", {3, 3});
      GraphBuilder::Ints(n, "strides", {stride, stride});
      GraphBuilder::Ints(n, "pads", {0, 0, 0, 0});
    });
    x = g.Node("Relu", {x}, name + ".relu");
  }
  x = g.Node("Flatten", {x}, "features", [](onnx::NodeProto* n) { GraphBuilder::Int(n, "axis", 1); });

  // The encoder head: the trunk flattens NHWC ((y*W + x)*C + c); ONNX's Flatten is NCHW.
  const nn::ImageShape f = policy.feature_shape();
  const nn::Parameter& head_w = param("actor.head.fc.weight");
  const int64_t latent = head_w.value.cols(), features = head_w.value.rows();
  std::vector<float> head(static_cast<std::size_t>(latent * features));
  for (int c = 0; c < f.c; ++c) {
    for (int yy = 0; yy < f.h; ++yy) {
      for (int xx = 0; xx < f.w; ++xx) {
        const int64_t nchw = (static_cast<int64_t>(c) * f.h + yy) * f.w + xx;
        const int64_t nhwc = (static_cast<int64_t>(yy) * f.w + xx) * f.c + c;
        for (int64_t l = 0; l < latent; ++l) head[l * features + nchw] = static_cast<float>(head_w.value(nhwc, l));
      }
    }
  }
  x = g.Gemm(x, head, Row(param("actor.head.fc.bias")), features, latent, "actor.head.fc");
  // LayerNorm over the latent (nn/layer_norm.h: biased variance, eps kDefaultEps), with no
  // broadcasting (OpenCV 4.6 refuses a [N, 1] divisor): x - mean(x) is x times the centring
  // matrix I - 11^T / L, and the variance, already repeated across the L columns, is the centred
  // squares times 11^T / L.
  const auto square_matrix = [&](bool centring) {
    std::vector<float> m(static_cast<std::size_t>(latent * latent));
    for (int64_t r = 0; r < latent; ++r) {
      for (int64_t c = 0; c < latent; ++c) m[r * latent + c] = (centring && r == c ? 1.0f : 0.0f) - 1.0f / latent;
    }
    if (!centring) {
      for (float& v : m) v = -v;
    }
    return m;
  };
  const std::vector<float> no_bias(static_cast<std::size_t>(latent), 0.0f);
  const std::string centred = g.Gemm(x, square_matrix(true), no_bias, latent, latent, "actor.head.ln.centred");
  const std::string squared = g.Node("Mul", {centred, centred}, "actor.head.ln.squared");
  const std::string var = g.Gemm(squared, square_matrix(false), no_bias, latent, latent, "actor.head.ln.variance");
  const std::string var_eps =
      g.Node("Add", {var, g.Constant("actor.head.ln.eps", {1}, {static_cast<float>(nn::LayerNorm::kDefaultEps)})},
             "actor.head.ln.variance_eps");
  const std::string std_dev = g.Node("Sqrt", {var_eps}, "actor.head.ln.std");
  x = g.Node("Div", {centred, std_dev}, "actor.head.ln.normalized");
  x = g.Node("Mul", {x, g.Constant("actor.head.ln.gain", {latent}, Row(param("actor.head.ln.gain")))},
             "actor.head.ln.scaled");
  x = g.Node("Add", {x, g.Constant("actor.head.ln.bias", {latent}, Row(param("actor.head.ln.bias")))}, "actor.head.ln");
  x = g.Node("Tanh", {x}, "latent");

  const policy::CfsMasks masks = policy.DeterministicMasks();
  x = g.Mask(x, masks.latent, "actor.cfs_latent");
  x = g.Node("Concat", {x, "goal", "velocity"}, "actor.input",
             [](onnx::NodeProto* n) { GraphBuilder::Int(n, "axis", 1); });
  x = g.Mask(x, masks.input, "actor.cfs_input");
  x = g.Node("Relu", {g.Linear(x, param("actor.fc1.weight"), param("actor.fc1.bias"), "actor.fc1")}, "actor.fc1.relu");
  x = g.Mask(x, masks.hidden1, "actor.cfs_hidden1");
  x = g.Node("Relu", {g.Linear(x, param("actor.fc2.weight"), param("actor.fc2.bias"), "actor.fc2")}, "actor.fc2.relu");
  x = g.Mask(x, masks.hidden2, "actor.cfs_hidden2");
  // fc3's first kActionDim columns are the mean (its others, the log-std, the deterministic
  // policy does not use).
  x = g.Linear(x, param("actor.fc3.weight"), param("actor.fc3.bias"), "actor.mean", obs::kActionDim);
  x = g.Node("Tanh", {x}, "action");

  const Eigen::Vector3d scale = obs::CommandScale(runtime.limits()), offset = obs::CommandOffset(runtime.limits());
  x = g.Node("Mul", {x, g.Constant("command_scale", {3}, {float(scale[0]), float(scale[1]), float(scale[2])})},
             "command_scaled");
  g.Node("Add", {x, g.Constant("command_offset", {3}, {float(offset[0]), float(offset[1]), float(offset[2])})},
         "command");

  std::string bytes;
  if (!model.SerializeToString(&bytes)) return Internal("cannot serialise the ONNX model");
  return bytes;
}

}  // namespace cfsnav::flight
