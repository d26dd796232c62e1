// The primitives every 3x3 convolution layer is made of (Conv2d, ConvTranspose2d, forward and
// backward), on one image at a time. Weights of a 3x3 layer are [9*C_in, C_out] with row
// (kh*3 + kw)*C_in + ci.
//
// Stride 1: on an NHWC image the row of 3*C floats starting at pixel (h, w + 0) holds the taps
// kw = 0..2 of all channels; seen as a matrix whose rows start C floats apart (they overlap),
// one kernel row kh is a single GEMM. Results land in an "extended" output of
// ExtendedRows(H, W) rows, one per input pixel position h*W + w; the rows with w >= W-2 are
// scratch. No im2col copy; the GEMMs run near SGEMM speed.
// Other strides (the first encoder layer, the last decoder layer: few channels) use im2col.
//
// Pure functions on caller memory; thread-safe. Scratch() hands out per-thread buffers.
#pragma once

#include <cstddef>

#include "common/nn/tensor.h"

namespace cfsnav::nn {

enum class Layout { kNHWC, kNCHW };

inline int ExtendedRows(int h, int w) { return (h - 3) * w + (w - 2); }

// out_ext[r, co] = sum_{kh, kw, ci} in[r + kh*W + kw, ci] * w[(kh*3 + kw)*C + ci, co].
void Correlate3x3Ext(const Scalar* in, int h, int w, int c, const Mat& weight, Scalar* out_ext);

// dweight[(kh*3 + kw)*C + ci, co] += sum_r in[r + kh*W + kw, ci] * g_ext[r, co]; g_ext must be
// zero on its scratch rows.
void Correlate3x3WeightGrad(const Scalar* in, int h, int w, int c, const Scalar* g_ext, int co, Mat* dweight);

// Extended rows -> compact [(H-2)*(W-2), co], adding `bias` when given.
void CompactExtended(const Scalar* ext, int h, int w, int co, const RowVec* bias, Scalar* out);
// Compact [(H-2)*(W-2), co] -> extended rows over an H x W grid, scratch rows zeroed.
void ExpandToExtended(const Scalar* compact, int h, int w, int co, Scalar* ext);
// Copies an (h, w, c) NHWC image into the centre of a zeroed (h+2p, w+2p, c) one.
void PadImage(const Scalar* in, int h, int w, int c, int pad, Scalar* out);

// cols[(oh*out_w + ow), (kh*3 + kw)*C + ci] = in[oh*stride + kh, ow*stride + kw, ci].
void Im2col(const Scalar* in, ImageShape in_shape, Layout layout, int stride, int out_h, int out_w, Scalar* cols);
// The adjoint of Im2col for NHWC: img[oh*stride + kh, ow*stride + kw, ci] += cols[...].
void Col2imAdd(const Scalar* cols, int out_h, int out_w, int stride, ImageShape img_shape, Scalar* img);

// A per-thread buffer of at least n floats; slot picks one of a few independent buffers.
Scalar* Scratch(int slot, std::size_t n);

}  // namespace cfsnav::nn
