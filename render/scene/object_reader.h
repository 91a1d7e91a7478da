// Reading a scene file's JSON objects key by key, for the scene files' parsers (internal to
// render/scene: it carries nlohmann's json header).
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "render/scene/scene_description.h"
#include "topology/base/base.h"

namespace topovol::scene_file {

using nlohmann::json;

// Reads one JSON object, remembering which keys were used so that finish() can refuse the rest.
class ObjectReader {
 public:
  ObjectReader(const json& object, std::string file, std::string where)
      : object_(object), file_(std::move(file)), where_(std::move(where)) {
    if (!object_.is_object()) fail(where_.empty() ? "the scene must be a JSON object" : where_ + " must be an object");
  }

  [[noreturn]] void fail(const std::string& what) const { throw InputError(file_ + ": " + what); }
  std::string keyPath(const std::string& key) const { return where_.empty() ? key : where_ + "." + key; }
  bool has(const std::string& key) const { return object_.contains(key); }

  const json& raw(const std::string& key) {
    used_.insert(key);
    if (!object_.contains(key)) fail("missing " + keyPath(key));
    return object_.at(key);
  }
  ObjectReader object(const std::string& key) { return ObjectReader(raw(key), file_, keyPath(key)); }

  double number(const std::string& key, double fallback, double lo, double hi) {
    if (!has(key)) return fallback;
    const json& v = raw(key);
    if (!v.is_number()) fail(keyPath(key) + " must be a number");
    const double x = v.get<double>();
    if (!(x >= lo && x <= hi))
      fail(keyPath(key) + " must be between " + format(lo) + " and " + format(hi) + " (got " + format(x) + ")");
    return x;
  }
  int integer(const std::string& key, int fallback, int lo, int hi) {
    if (!has(key)) return fallback;
    const json& v = raw(key);
    if (!v.is_number_integer()) fail(keyPath(key) + " must be a whole number");
    // Compared as a double: an unsigned 2^63 must not read as a negative int64 (the message shows the text).
    const double x = v.get<double>();
    if (x < lo || x > hi)
      fail(keyPath(key) + " must be between " + std::to_string(lo) + " and " + std::to_string(hi) + " (got " +
           v.dump() + ")");
    return static_cast<int>(v.get<int64_t>());
  }
  bool boolean(const std::string& key, bool fallback) {
    if (!has(key)) return fallback;
    const json& v = raw(key);
    if (!v.is_boolean()) fail(keyPath(key) + " must be true or false");
    return v.get<bool>();
  }
  std::string text(const std::string& key, const std::string& fallback) {
    if (!has(key)) return fallback;
    const json& v = raw(key);
    if (!v.is_string()) fail(keyPath(key) + " must be a string");
    return v.get<std::string>();
  }
  std::array<double, 3> vec3(const std::string& key, std::array<double, 3> fallback) {
    if (!has(key)) return fallback;
    const std::vector<double> v = numbers(raw(key), keyPath(key), 3);
    return {v[0], v[1], v[2]};
  }
  // An array of numbers, of `count` entries if count > 0.
  std::vector<double> numbers(const json& v, const std::string& path, std::size_t count) const {
    if (!v.is_array() || (count > 0 && v.size() != count))
      fail(path + " must be an array of " + (count > 0 ? std::to_string(count) + " " : "") + "numbers");
    std::vector<double> out;
    for (const json& x : v) {
      if (!x.is_number() || !std::isfinite(x.get<double>())) fail(path + " must hold finite numbers");
      out.push_back(x.get<double>());
    }
    return out;
  }
  std::vector<uint32_t> segmentIds(const std::string& key) {
    std::vector<uint32_t> ids;
    if (!has(key)) return ids;
    const json& v = raw(key);
    if (!v.is_array()) fail(keyPath(key) + " must be an array of segment ids");
    for (const json& x : v) {
      if (!x.is_number_integer() || x.get<int64_t>() < 0 || x.get<int64_t>() > UINT32_MAX)
        fail(keyPath(key) + " must hold segment ids (whole numbers >= 0)");
      ids.push_back(x.get<uint32_t>());
    }
    return ids;
  }

  // Refuses every key that was not read.
  void finish() const {
    for (const auto& [key, value] : object_.items())
      if (!used_.count(key)) fail("unknown key " + keyPath(key));
  }

  const std::string& file() const { return file_; }

 private:
  static std::string format(double x) {
    std::ostringstream s;
    s << x;
    return s.str();
  }

  const json& object_;
  std::string file_, where_;
  std::set<std::string> used_;
};

// The render section of a scene file (render_file.cpp): read over `settings` (the defaults, and
// the image size read before), and written back.
void readRender(ObjectReader render, RenderSettings& settings);
json renderJson(const RenderSettings& settings);

// A transfer function object and its JSON (scene_file.cpp).
TransferFunction readTransferFunction(ObjectReader r);
json toJson(const TransferFunction& tf);

}  // namespace topovol::scene_file
