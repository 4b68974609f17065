#pragma once
// The request handlers of `gmi serve`: plain functions from a request (method, raw target, body) to
// a reply (status, content type, body), with no socket in sight, so tests call them directly
// (tests/server). The HTTP layer (http.hpp) only moves bytes between cpp-httplib and
// Service::handle.
//
// Routes (docs/serve.md has every field):
//   GET  /api/character.glb  the model's character (GLB: skinned mesh or generated body)
//   GET  /api/model       the model summary: axes, units, bounds, samples and their control
//   vectors,
//                         mode, frame rate, skeleton (names, parents, body root, feet)
//   POST /api/synthesize  {"control": [..D numbers], "bvh": false, "allow_extrapolation": false}
//                         joint positions per output frame, foot contacts, weights and rho
//                         (per aligned frame and overall); the BVH text when "bvh" is true
//   POST /api/weights     {"control": [..]}: weights per aligned frame and rho, without the motion
//   POST /api/grid        {"axis_x": 0, "axis_y": 1, "fixed": [..], "nx": 40, "ny": 40,
//                         "x_min", "x_max", "y_min", "y_max" (optional)}: rho on a grid
//   POST /api/variogram   {"frame": t}: the frame's fitted per-pose variogram, its curve, and theta
//                         over time
//   GET  /<file>          static files of the page, only from the folder given (none without one)
//
// Every bad request gets a 4xx with the JSON body {"error": {"field", "message", "hint"}} naming
// the field; nothing a client sends can crash the process or keep a thread busy longer than the
// limits of server/limits.hpp allow.
//
// Threads: Service::handle may be called from any number of threads at once. The model is shared
// read-only; each call leases a Synthesizer from a pool (one per concurrent request at most, made
// on first need and reused).

#include <filesystem>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "gmi/runtime/model.hpp"
#include "gmi/runtime/synthesizer.hpp"

namespace gmi::server {

// The API's content type (with a charset parameter: see mime_type in service.cpp).
inline constexpr const char* kJsonType = "application/json; charset=utf-8";

struct Reply {
  int status = 200;
  std::string content_type = kJsonType;
  std::string body;
  // Extra headers (name, value), e.g. Content-Disposition of a BVH download.
  std::vector<std::pair<std::string, std::string>> headers;
};

// Synthesizers over one model, lent one per caller at a time. Thread-safe.
class SynthesizerPool {
 public:
  explicit SynthesizerPool(std::shared_ptr<const Model> model) : model_(std::move(model)) {}

  // Returns the synthesizer to the pool when destroyed.
  class Lease {
   public:
    Lease(SynthesizerPool& pool, std::unique_ptr<Synthesizer> s) : pool_(&pool), s_(std::move(s)) {}
    Lease(Lease&&) = default;
    Lease(const Lease&) = delete;
    Lease& operator=(const Lease&) = delete;
    Lease& operator=(Lease&&) = delete;
    ~Lease();
    Synthesizer& operator*() const { return *s_; }
    Synthesizer* operator->() const { return s_.get(); }

   private:
    SynthesizerPool* pool_;
    std::unique_ptr<Synthesizer> s_;
  };
  Lease acquire();
  // Synthesizers made so far (the peak number of concurrent leases).
  int created() const;

 private:
  std::shared_ptr<const Model> model_;
  mutable std::mutex mutex_;
  std::vector<std::unique_ptr<Synthesizer>> free_;
  int created_ = 0;
};

// Page files: GET targets resolved inside one folder, never outside it.
class StaticFiles {
 public:
  // `root`: an existing folder (gmi::Error otherwise); its canonical path is fixed here.
  explicit StaticFiles(const std::filesystem::path& root);
  const std::filesystem::path& root() const { return root_; }
  // The file a raw request target names ("/", "/index.html", "/app.js?v=2"), or a 4xx Reply:
  // 400 for a target that is not a plain absolute path, has a malformed or control-byte percent
  // escape, a backslash, or a "." or ".." segment (raw or percent-encoded); 404 for a missing
  // file, a folder (other than the root, which gives index.html) or a hidden name; 403 for a path
  // that resolves (through a link) outside the root.
  Reply serve(std::string_view raw_target) const;

 private:
  std::filesystem::path root_;
};

class Service {
 public:
  // `static_root`: the page's folder, or nullopt to serve the API only.
  explicit Service(std::shared_ptr<const Model> model,
                   std::optional<std::filesystem::path> static_root = std::nullopt);

  // One request: method ("GET", "POST", ...), raw target as sent (path and query, not decoded),
  // body. Never throws.
  Reply handle(std::string_view method, std::string_view raw_target, std::string_view body);

  // The handlers behind the routes (public for tests). Each takes the request body and returns a
  // reply; a bad request is a 4xx reply, not an exception.
  Reply model_summary() const;
  // The model's file (Model::serialize), which the page loads into its WebAssembly runtime.
  Reply model_file() const;
  // The model's character as a GLB (gmi::model_character: the samples' skinned mesh or the
  // generated body, rest pose, metres), which the page draws; 404 when it has none.
  Reply character_file() const;
  Reply synthesize(std::string_view body);
  Reply weights(std::string_view body);
  Reply grid(std::string_view body) const;
  Reply variogram(std::string_view body) const;

  const Model& model() const { return *model_; }
  const SynthesizerPool& pool() const { return pool_; }

 private:
  std::shared_ptr<const Model> model_;
  SynthesizerPool pool_;
  std::optional<StaticFiles> static_;
  std::string summary_;      // the model summary's JSON, made once
  std::string model_bytes_;  // the model's file, made once
  std::string character_;    // the model's character (GLB), made once; empty when it has none
  std::string character_error_;  // why it has none
};

// The JSON error body for `status`: {"error": {"field": ..., "message": ..., "hint": ...}}.
Reply error_reply(int status, const std::string& field, const std::string& message,
                  const std::string& hint = {});

}  // namespace gmi::server
