#pragma once
// The largest requests `gmi serve` accepts (core/limits.hpp's style: every size a client can ask
// for is checked against one of these before anything is allocated or computed for it, and refused
// with a 4xx naming the field). docs/serve.md lists them.

#include <cstddef>

namespace gmi::server::limits {

// Bytes of one request body (JSON). A control vector of a few dozen numbers needs well under 1 KB.
inline constexpr std::size_t kMaxBodyBytes = 64 * 1024;
// Bytes of one request's line and headers together (431 beyond): a browser sends well under 2 KB.
inline constexpr std::size_t kMaxHeaderBytes = 32 * 1024;
// Bytes of the request target (path and query).
inline constexpr std::size_t kMaxTargetBytes = 2048;
// Cells of one reliability grid (nx * ny) and per axis: 160 x 160 at N = 69 is well under a second.
inline constexpr long kMaxGridCells = 160L * 160L;
inline constexpr long kMaxGridAxisCells = 400;
// Output frames of a synthesized motion sent back (the length bound keeps real models far below).
inline constexpr long kMaxResponseFrames = 20'000;
// Bytes of one static file served.
inline constexpr std::size_t kMaxStaticFileBytes = 32u * 1024u * 1024u;
// How far outside the samples' bounds a control vector may be, as a fraction of each axis's range
// (Model::check_control's excess): without "allow_extrapolation" 0.05 (as gmi synth), with it 1.
inline constexpr double kBoundsMargin = 0.05;
inline constexpr double kMaxExtrapolation = 1.0;
// Request worker threads of the HTTP layer (each holds at most one Synthesizer at a time).
inline constexpr int kMaxThreads = 64;
// Bytes a chunked body may take on the wire, its chunk-size lines and trailer included (its
// decoded bytes stop at kMaxBodyBytes).
inline constexpr std::size_t kMaxChunkedBodyBytes = 2 * kMaxBodyBytes + 4096;
// Connections waiting for a request (HttpSettings::max_idle_connections' largest value) and
// connections with a request waiting for a worker thread (beyond: closed): with kMaxThreads the
// server holds under 1024 sockets (the usual open-file limit; httplib cannot serve a socket
// numbered 1024 or above).
inline constexpr int kMaxIdleConnections = 400;
inline constexpr int kMaxQueuedConnections = 256;
// Connections the kernel completes before the server accepts them (httplib's own is 5).
inline constexpr int kListenBacklog = 128;

}  // namespace gmi::server::limits
