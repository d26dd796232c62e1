#include "common/nn/bf16.h"

#include <oneapi/dnnl/dnnl.hpp>

#include <array>
#include <map>
#include <optional>
#include <unordered_map>

namespace cfsnav::nn {
namespace bf16 {
namespace {

namespace dn = dnnl;
using dt = dn::memory::data_type;
using tag = dn::memory::format_tag;

// Operands travel as float32 at the API and are reordered (rounded) into bf16 buffers that
// the primitive chose the layout of; oneDNN's reorders do the rounding (to nearest even).
struct Converted {
  dn::reorder reorder;
  dn::memory memory;  // owns its buffer
};

// With accumulate, a primitive adds its result to what its destination holds.
dn::primitive_attr Accumulating(bool accumulate) {
  dn::primitive_attr attr;
  if (accumulate) {
    dn::post_ops sum;
    sum.append_sum(1.f);
    attr.set_post_ops(sum);
  }
  return attr;
}

dn::reorder MakeReorder(const dn::engine& engine, const dn::memory::desc& from, const dn::memory::desc& to,
                        bool accumulate) {
  return dn::reorder(dn::reorder::primitive_desc(engine, from, engine, to, Accumulating(accumulate)));
}

Converted MakeConversion(const dn::engine& engine, const dn::memory::desc& from, const dn::memory::desc& to) {
  return {MakeReorder(engine, from, to, /*accumulate=*/false), dn::memory(to, engine)};
}

dn::memory::desc Image(int batch, ImageShape s, Layout layout, dt type) {
  const dn::memory::dims dims = {batch, s.c, s.h, s.w};
  if (layout == Layout::kNCHW) return {dims, type, tag::nchw};
  return {dims, type, tag::nhwc};
}

// The caller's [9*A, B] float kernel as oneDNN's {OC, IC, KH, KW} weights.
dn::memory::desc UserWeights(const ConvShape& s) {
  const dn::memory::dim ic = s.in.c, oc = s.out_c, taps = ic * oc;
  const dn::memory::dims strides =
      s.taps == TapOrder::kInOut ? dn::memory::dims{1, oc, 3 * taps, taps} : dn::memory::dims{ic, 1, 3 * taps, taps};
  return {{oc, ic, 3, 3}, dt::f32, strides};
}

struct ConvPrimitives {
  dn::convolution_forward::primitive_desc hint;  // forward_training: the backward passes' hint
  // Each pass, built on first use.
  struct Forward {
    dn::convolution_forward primitive;
    Converted src, weights;
  };
  struct BackwardData {
    dn::convolution_backward_data primitive;
    Converted diff_dst, weights;
  };
  struct BackwardWeights {
    dn::convolution_backward_weights primitive;
    Converted src, diff_dst;
    dn::memory diff_weights;    // in the primitive's layout
    dn::reorder add_to_caller;  // diff_weights, summed into the caller's gradient
  };
  std::optional<Forward> forward, forward_with_bias;
  std::optional<BackwardData> backward_data;
  std::optional<BackwardWeights> backward_weights;
};

struct MatMulPrimitive {
  dn::matmul primitive;
  Converted a, b;
};

// One per thread: oneDNN primitives may run concurrently, but the buffers inside are the
// thread's own.
struct Context {
  dn::engine engine{dn::engine::kind::cpu, 0};
  dn::stream stream{engine};
  std::map<std::array<int, 8>, ConvPrimitives> convs;
  std::map<std::array<int, 6>, MatMulPrimitive> matmuls;
};

Context& ThisThread() {
  thread_local Context context;
  return context;
}

dn::memory::dims Twice(int v) { return {v, v}; }

// src bf16 NHWC, weights bf16 in the layout the primitive picks, dst float32 NHWC.
dn::convolution_forward::primitive_desc ForwardPass(const ConvShape& s, bool with_bias, const dn::engine& engine) {
  const dn::memory::desc bias = with_bias ? dn::memory::desc({s.out_c}, dt::f32, tag::a) : dn::memory::desc();
  const dn::convolution_forward::desc desc(
      dn::prop_kind::forward_training, dn::algorithm::convolution_direct, Image(s.batch, s.in, Layout::kNHWC, dt::bf16),
      dn::memory::desc({s.out_c, s.in.c, 3, 3}, dt::bf16, tag::any), bias,
      Image(s.batch, s.OutShape(), Layout::kNHWC, dt::f32), Twice(s.stride), Twice(s.pad), Twice(s.pad));
  return {desc, engine};
}

ConvPrimitives& ConvFor(const ConvShape& s) {
  Context& c = ThisThread();
  const std::array<int, 8> key = {
      s.batch, s.in.h,   s.in.w, s.in.c,
      s.out_c, s.stride, s.pad,  static_cast<int>(s.in_layout) * 2 + static_cast<int>(s.taps)};
  auto it = c.convs.find(key);
  if (it != c.convs.end()) return it->second;
  return c.convs.emplace(key, ConvPrimitives{.hint = ForwardPass(s, false, c.engine)}).first->second;
}

}  // namespace

bool Supported() {
  const auto isa = static_cast<unsigned>(dn::get_effective_cpu_isa());
  const auto bf16 = static_cast<unsigned>(dn::cpu_isa::avx512_core_bf16);
  return (isa & bf16) == bf16;  // the ISA values are nested bit sets; AMX includes BF16
}

ImageShape ConvShape::OutShape() const {
  return {(in.h + 2 * pad - 3) / stride + 1, (in.w + 2 * pad - 3) / stride + 1, out_c};
}

void ConvForward(const ConvShape& s, const float* x, const float* weight, const float* bias, float* y) {
  Context& c = ThisThread();
  ConvPrimitives& p = ConvFor(s);
  auto& pass = bias != nullptr ? p.forward_with_bias : p.forward;
  const ImageShape out = s.OutShape();
  if (!pass) {
    const dn::convolution_forward::primitive_desc pd = ForwardPass(s, bias != nullptr, c.engine);
    pass.emplace(ConvPrimitives::Forward{
        .primitive = dn::convolution_forward(pd),
        .src = MakeConversion(c.engine, Image(s.batch, s.in, s.in_layout, dt::f32), pd.src_desc()),
        .weights = MakeConversion(c.engine, UserWeights(s), pd.weights_desc())});
  }
  dn::memory x_user(Image(s.batch, s.in, s.in_layout, dt::f32), c.engine, const_cast<float*>(x));
  dn::memory w_user(UserWeights(s), c.engine, const_cast<float*>(weight));
  dn::memory y_user(Image(s.batch, out, Layout::kNHWC, dt::f32), c.engine, y);
  pass->src.reorder.execute(c.stream, x_user, pass->src.memory);
  pass->weights.reorder.execute(c.stream, w_user, pass->weights.memory);
  std::unordered_map<int, dn::memory> args = {
      {DNNL_ARG_SRC, pass->src.memory}, {DNNL_ARG_WEIGHTS, pass->weights.memory}, {DNNL_ARG_DST, y_user}};
  if (bias != nullptr) {
    args.emplace(DNNL_ARG_BIAS, dn::memory({{s.out_c}, dt::f32, tag::a}, c.engine, const_cast<float*>(bias)));
  }
  pass->primitive.execute(c.stream, args);
  c.stream.wait();
  FlopCounter::Add(2.0 * s.batch * out.h * out.w * 9 * s.in.c * s.out_c);
}

void ConvBackwardData(const ConvShape& s, const float* dy, const float* weight, float* dx) {
  Context& c = ThisThread();
  ConvPrimitives& p = ConvFor(s);
  const ImageShape out = s.OutShape();
  if (!p.backward_data) {
    const dn::convolution_backward_data::desc desc(
        dn::algorithm::convolution_direct, Image(s.batch, s.in, Layout::kNHWC, dt::f32),
        dn::memory::desc({s.out_c, s.in.c, 3, 3}, dt::bf16, tag::any), Image(s.batch, out, Layout::kNHWC, dt::bf16),
        Twice(s.stride), Twice(s.pad), Twice(s.pad));
    const dn::convolution_backward_data::primitive_desc pd(desc, c.engine, p.hint);
    p.backward_data.emplace(ConvPrimitives::BackwardData{
        .primitive = dn::convolution_backward_data(pd),
        .diff_dst = MakeConversion(c.engine, Image(s.batch, out, Layout::kNHWC, dt::f32), pd.diff_dst_desc()),
        .weights = MakeConversion(c.engine, UserWeights(s), pd.weights_desc())});
  }
  auto& pass = *p.backward_data;
  dn::memory dy_user(Image(s.batch, out, Layout::kNHWC, dt::f32), c.engine, const_cast<float*>(dy));
  dn::memory w_user(UserWeights(s), c.engine, const_cast<float*>(weight));
  dn::memory dx_user(Image(s.batch, s.in, Layout::kNHWC, dt::f32), c.engine, dx);
  pass.diff_dst.reorder.execute(c.stream, dy_user, pass.diff_dst.memory);
  pass.weights.reorder.execute(c.stream, w_user, pass.weights.memory);
  pass.primitive.execute(c.stream, {{DNNL_ARG_DIFF_DST, pass.diff_dst.memory},
                                    {DNNL_ARG_WEIGHTS, pass.weights.memory},
                                    {DNNL_ARG_DIFF_SRC, dx_user}});
  c.stream.wait();
  FlopCounter::Add(2.0 * s.batch * out.h * out.w * 9 * s.in.c * s.out_c);
}

void ConvBackwardWeights(const ConvShape& s, const float* x, const float* dy, float* dweight) {
  Context& c = ThisThread();
  ConvPrimitives& p = ConvFor(s);
  const ImageShape out = s.OutShape();
  if (!p.backward_weights) {
    const dn::convolution_backward_weights::desc desc(
        dn::algorithm::convolution_direct, Image(s.batch, s.in, Layout::kNHWC, dt::bf16),
        dn::memory::desc({s.out_c, s.in.c, 3, 3}, dt::f32, tag::any), Image(s.batch, out, Layout::kNHWC, dt::bf16),
        Twice(s.stride), Twice(s.pad), Twice(s.pad));
    const dn::convolution_backward_weights::primitive_desc pd(desc, c.engine, p.hint);
    ConvPrimitives::BackwardWeights pass{
        .primitive = dn::convolution_backward_weights(pd),
        .src = MakeConversion(c.engine, Image(s.batch, s.in, s.in_layout, dt::f32), pd.src_desc()),
        .diff_dst = MakeConversion(c.engine, Image(s.batch, out, Layout::kNHWC, dt::f32), pd.diff_dst_desc()),
        .diff_weights = dn::memory(pd.diff_weights_desc(), c.engine),
        .add_to_caller = MakeReorder(c.engine, pd.diff_weights_desc(), UserWeights(s), /*accumulate=*/true)};
    p.backward_weights.emplace(std::move(pass));
  }
  auto& pass = *p.backward_weights;
  dn::memory x_user(Image(s.batch, s.in, s.in_layout, dt::f32), c.engine, const_cast<float*>(x));
  dn::memory dy_user(Image(s.batch, out, Layout::kNHWC, dt::f32), c.engine, const_cast<float*>(dy));
  dn::memory dw_user(UserWeights(s), c.engine, dweight);
  pass.src.reorder.execute(c.stream, x_user, pass.src.memory);
  pass.diff_dst.reorder.execute(c.stream, dy_user, pass.diff_dst.memory);
  pass.primitive.execute(c.stream, {{DNNL_ARG_SRC, pass.src.memory},
                                    {DNNL_ARG_DIFF_DST, pass.diff_dst.memory},
                                    {DNNL_ARG_DIFF_WEIGHTS, pass.diff_weights}});
  pass.add_to_caller.execute(c.stream, pass.diff_weights, dw_user);
  c.stream.wait();
  FlopCounter::Add(2.0 * s.batch * out.h * out.w * 9 * s.in.c * s.out_c);
}

void MatMul(const float* a, bool transpose_a, const float* b, bool transpose_b, int m, int n, int k, float* c,
            bool accumulate) {
  Context& ctx = ThisThread();
  const dn::memory::dim mm = m, nn = n, kk = k;
  const dn::memory::desc a_user({mm, kk}, dt::f32, transpose_a ? dn::memory::dims{1, mm} : dn::memory::dims{kk, 1});
  const dn::memory::desc b_user({kk, nn}, dt::f32, transpose_b ? dn::memory::dims{1, kk} : dn::memory::dims{nn, 1});
  const dn::memory::desc c_desc({mm, nn}, dt::f32, tag::ab);
  const std::array<int, 6> key = {m, n, k, transpose_a, transpose_b, accumulate};
  auto it = ctx.matmuls.find(key);
  if (it == ctx.matmuls.end()) {
    const dn::matmul::primitive_desc pd(dn::matmul::desc(dn::memory::desc({mm, kk}, dt::bf16, tag::any),
                                                         dn::memory::desc({kk, nn}, dt::bf16, tag::any), c_desc),
                                        Accumulating(accumulate), ctx.engine);
    it = ctx.matmuls
             .emplace(key, MatMulPrimitive{.primitive = dn::matmul(pd),
                                           .a = MakeConversion(ctx.engine, a_user, pd.src_desc()),
                                           .b = MakeConversion(ctx.engine, b_user, pd.weights_desc())})
             .first;
  }
  MatMulPrimitive& p = it->second;
  dn::memory a_mem(a_user, ctx.engine, const_cast<float*>(a)), b_mem(b_user, ctx.engine, const_cast<float*>(b));
  dn::memory c_mem(c_desc, ctx.engine, c);
  p.a.reorder.execute(ctx.stream, a_mem, p.a.memory);
  p.b.reorder.execute(ctx.stream, b_mem, p.b.memory);
  p.primitive.execute(ctx.stream, {{DNNL_ARG_SRC, p.a.memory}, {DNNL_ARG_WEIGHTS, p.b.memory}, {DNNL_ARG_DST, c_mem}});
  ctx.stream.wait();
  FlopCounter::Add(2.0 * m * n * k);
}

}  // namespace bf16

PrecisionChoice ChoosePrecision(Precision asked) {
  if (asked == Precision::kFp32) return {};
#ifdef CFSNAV_NN_DOUBLE
  return {Precision::kFp32, "bf16 asked for, float64 computed (the gradient checks' build)"};
#else
  if (!bf16::Supported()) {
    return {Precision::kFp32,
            "bf16 asked for, but this CPU (or DNNL_MAX_CPU_ISA) lacks AVX-512 BF16: computing in float32"};
  }
  return {Precision::kBf16, ""};
#endif
}

}  // namespace cfsnav::nn
