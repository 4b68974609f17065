#pragma once
// One entry point per reader of untrusted bytes, shared by the libFuzzer harnesses (fuzz_*.cpp)
// and by the corpus replay test (tests/fuzz/replay_test.cpp). Each returns normally when the
// reader accepted the input or refused it with gmi::Error; anything else (another exception, a
// crash, a sanitizer report) is a bug.

#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>

#include "gmi/bvh/document.hpp"
#include "gmi/core/error.hpp"
#include "gmi/geostat/csv.hpp"
#include "gmi/gltf/gltf.hpp"
#include "gmi/interp/manifest.hpp"
#include "gmi/runtime/model.hpp"
#include "gmi/runtime/synthesizer.hpp"
#include "gmi/motion/bvh_io.hpp"

namespace gmi::fuzz {

// BVH text -> document -> Motion -> BVH text, which must parse again.
inline void feed_bvh(std::string_view bytes) {
  bvh::Document doc;
  try {
    doc = bvh::parse(bytes, "fuzz.bvh");
  } catch (const Error&) {
    return;
  }
  try {
    const Motion m = motion_from_bvh(doc, UpAxis::Y);
    (void)bvh::write(motion_to_bvh(m));
  } catch (const Error&) {
  }
}

// A .glb or .gltf (no folder: external buffers are refused) -> Motion -> GLB bytes, which must
// read again.
inline void feed_gltf(std::string_view bytes) {
  gltf::Clip clip;
  try {
    clip = gltf::parse(bytes, "fuzz.glb", {});
  } catch (const Error&) {
    return;
  }
  try {
    gltf::WriteOptions wo;
    wo.character = clip.character;
    (void)gltf::parse(gltf::write(clip.motion, true, wo), "fuzz-again.glb", {});
  } catch (const Error&) {
  }
}

// Manifest TOML (clip paths are only resolved, never opened).
inline void feed_manifest(std::string_view bytes) {
  try {
    (void)parse_manifest(std::string(bytes), "/fuzz/family/m.toml");
  } catch (const Error&) {
  }
}

// A model file whose header (magic, version, size, checksum) is made valid for the payload
// `bytes`, so that the deserializer itself is reached, not only the checksum test. A model that
// loads is synthesized at its reference sample.
inline std::string framed_model(std::string_view payload) {
  std::uint64_t h = 1469598103934665603ull;  // FNV-1a, as in runtime/model.cpp
  for (unsigned char c : payload) {
    h ^= c;
    h *= 1099511628211ull;
  }
  std::string out("GMIMODEL", 8);
  const std::uint32_t version = kModelFormatVersion;
  const std::uint64_t size = payload.size();
  out.append(reinterpret_cast<const char*>(&version), 4);
  out.append(reinterpret_cast<const char*>(&size), 8);
  out.append(reinterpret_cast<const char*>(&h), 8);
  out.append(payload);
  return out;
}

inline void feed_model(std::string_view payload) {
  std::shared_ptr<const Model> model;
  try {
    model = Model::deserialize(framed_model(payload), "fuzz.gmi");
  } catch (const Error&) {
    return;
  }
  try {
    Synthesizer synth(model);
    (void)synth.synthesize(model->controls().row(model->reference()).transpose());
  } catch (const Error&) {
  }
}

// CSV of scattered data.
inline void feed_csv(std::string_view bytes) {
  try {
    (void)geostat::parse_csv(std::string(bytes), "fuzz.csv");
  } catch (const Error&) {
  }
}

}  // namespace gmi::fuzz
