// The encoding of the persisted replay's files (idl/replay.proto): a segment or a manifest is a
// message, zlib-compressed, in a sealed envelope
//
//   8 bytes magic ("CFSNVSEG" or "CFSNVMAN") | u64 message bytes | u64 compressed bytes |
//   u32 CRC32 of the 24 bytes before it and the compressed bytes | compressed bytes
//
// (little endian), so that a file cut at any byte, or any flipped bit, reads as corrupt. The only
// owner of this format: the store writes and reads through it, the fuzzer feeds it.
// Pure functions; thread-safe.
#pragma once

#include <string>
#include <string_view>

#include "common/util/status.h"
#include "learner/replay/replay_buffer.h"
#include "replay.pb.h"

namespace cfsnav::learner::replay {

enum class FileKind { kSegment, kManifest };

// Frame ids and seqs above this are corrupt (a learner adds a few thousand a second: 2^62 is
// millions of years), so counting on from any accepted value cannot overflow.
constexpr int64_t kMaxCount = int64_t{1} << 62;

std::string EncodeSegment(const cfsnav::replay::Segment& segment);
std::string EncodeManifest(const cfsnav::replay::Manifest& manifest);
// kDataLoss naming `name` and what is wrong (truncated, CRC, does not parse).
Expected<cfsnav::replay::Segment> DecodeSegment(std::string_view bytes, const std::string& name);
Expected<cfsnav::replay::Manifest> DecodeManifest(std::string_view bytes, const std::string& name);
// The CRC an encoded file carries (what a manifest records of a segment); 0 if it has no header.
uint32_t SealedCrc(std::string_view bytes);
// Whether `bytes` are a whole, uncorrupted file of `kind` (magic, length, CRC), without
// decompressing it; the error is DecodeSegment's / DecodeManifest's.
Status CheckSealed(FileKind kind, std::string_view bytes, const std::string& name);

// A segment of what `chunk` holds, for frames of `frame_bytes` in stacks of `stack_frames`.
cfsnav::replay::Segment SegmentFromChunk(uint64_t id, std::size_t frame_bytes, int stack_frames,
                                         const ReplayChunk& chunk);
// Back, checking the segment's shape against the buffer's (frame bytes, stack, column lengths,
// ascending non-zero frame ids); the error names `name` and the field.
Expected<ReplayChunk> ChunkFromSegment(const cfsnav::replay::Segment& segment, std::size_t frame_bytes,
                                       int stack_frames, const std::string& name);

}  // namespace cfsnav::learner::replay
