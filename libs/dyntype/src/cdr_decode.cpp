#include "mitori/dyntype/cdr.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cstring>
#include <limits>
#include <map>
#include <optional>
#include <type_traits>
#include <utility>

namespace mitori::dyn {
namespace {

using json = nlohmann::ordered_json;

constexpr std::size_t kHeadCount = 8;
// Elements that take no bytes (empty structs) cannot be checked against the bytes left, so
// their count gets a fixed ceiling instead.
constexpr std::size_t kMaxZeroSizeElements = 65536;
constexpr std::size_t kSaturated = std::numeric_limits<std::size_t>::max();

std::size_t sat_add(std::size_t a, std::size_t b) { return a > kSaturated - b ? kSaturated : a + b; }
std::size_t sat_mul(std::size_t a, std::size_t b) {
  if (a == 0 || b == 0) return 0;
  return a > kSaturated / b ? kSaturated : a * b;
}

std::string hex32(std::uint32_t v) {
  static const char* digits = "0123456789abcdef";
  std::string s = "0x";
  for (int i = 28; i >= 0; i -= 4) s += digits[(v >> i) & 0xfu];
  return s;
}

// JSON strings must be UTF-8 (nlohmann's dump throws otherwise); bytes from the network are
// not, so invalid sequences become U+FFFD.
std::string sanitize_utf8(const char* p, std::size_t n) {
  std::string out;
  out.reserve(n);
  std::size_t i = 0;
  const auto u = [&](std::size_t k) { return static_cast<unsigned char>(p[k]); };
  while (i < n) {
    const unsigned char c = u(i);
    std::size_t len = c < 0x80 ? 1 : (c >> 5) == 0x6 ? 2 : (c >> 4) == 0xe ? 3 : (c >> 3) == 0x1e ? 4 : 0;
    bool ok = len != 0 && i + len <= n;
    for (std::size_t k = 1; ok && k < len; ++k) ok = (u(i + k) & 0xc0) == 0x80;
    if (ok && len == 2) ok = c >= 0xc2;
    if (ok && len == 3) {
      const unsigned cp = ((c & 0xfu) << 12) | ((u(i + 1) & 0x3fu) << 6) | (u(i + 2) & 0x3fu);
      ok = cp >= 0x800 && (cp < 0xd800 || cp > 0xdfff);
    }
    if (ok && len == 4) {
      const unsigned cp =
          ((c & 0x7u) << 18) | ((u(i + 1) & 0x3fu) << 12) | ((u(i + 2) & 0x3fu) << 6) | (u(i + 3) & 0x3fu);
      ok = cp >= 0x10000 && cp <= 0x10ffff;
    }
    if (ok) {
      out.append(p + i, len);
      i += len;
    } else {
      out += "\xef\xbf\xbd";
      ++i;
    }
  }
  return out;
}

json char_json(unsigned char c) {
  // Char8 holds one byte; bytes above 0x7f are shown as their Latin-1 code point.
  std::string s;
  if (c < 0x80) {
    s.push_back(static_cast<char>(c));
  } else {
    s.push_back(static_cast<char>(0xc0 | (c >> 6)));
    s.push_back(static_cast<char>(0x80 | (c & 0x3f)));
  }
  return s;
}

struct PathSeg {
  const std::string* name;  // nullptr: an index
  std::size_t index;
};

class Reader {
 public:
  Reader(const std::byte* body, std::size_t size, bool little, bool xcdr2, const DecodeOptions& options)
      : p_(body),
        end_(size),
        swap_(little != (std::endian::native == std::endian::little)),
        v2_(xcdr2),
        opt_(options),
        default_budget_(std::max<std::size_t>(std::size_t{1} << 16, sat_mul(size, 16))) {}

  std::size_t pos() const { return pos_; }
  const std::string& error() const { return error_; }

  // out == nullptr skips the value: sizes are still checked, nothing is built.
  bool value(const Type& t, json* out, int depth) {
    if (depth > kMaxTypeDepth) return fail("type nested deeper than " + std::to_string(kMaxTypeDepth));
    switch (t.kind) {
      case Kind::String: return string(t, out);
      case Kind::Struct: return structure(t, out, depth);
      case Kind::Sequence: return sequence(t, out, depth);
      case Kind::Array: return array(t, out, depth);
      default: return plain_run(t, 1, out, false);
    }
  }

  // Positions the reader at the value of member `index` of struct `t`; `present` is false
  // when the sample does not carry it. Used by FieldPath: the limits it sets are not restored.
  bool seek_member(const Type& t, std::size_t index, bool& present, int depth) {
    present = false;
    if (t.extensibility == Extensibility::Mutable) {
      return v2_ ? mutable2(t, nullptr, depth, index, &present) : param_list(t, nullptr, depth, index, &present);
    }
    if (v2_ && t.extensibility == Extensibility::Appendable && !dheader()) return false;
    for (std::size_t i = 0; i < t.members.size(); ++i) {
      const Member& m = t.members[i];
      if (v2_ && t.extensibility == Extensibility::Appendable && pos_ >= end_) return true;
      if (i == index) {
        if (!m.optional) {
          present = true;
          return true;
        }
        return optional_header(m, present);
      }
      if (!member(m, nullptr, depth)) return false;
    }
    return true;
  }

  bool make_default(const Type& t, json& out, int depth) { return default_of(t, out, depth); }

  bool read_integer(const Type& t, std::optional<std::uint64_t>& out) {
    out.reset();
    const std::size_t size = wire_size(t);
    if (size == 0 || t.kind == Kind::Float32 || t.kind == Kind::Float64) return fail("not an integer field");
    const bool is_signed = t.kind == Kind::Int8 || t.kind == Kind::Int16 || t.kind == Kind::Int32 ||
                           t.kind == Kind::Int64 || t.kind == Kind::Enum;
    if (!align(size) || !need(size, "an integer")) return false;
    std::uint64_t raw = 0;
    switch (size) {
      case 1: raw = get_raw<std::uint8_t>(); break;
      case 2: raw = get_raw<std::uint16_t>(); break;
      case 4: raw = get_raw<std::uint32_t>(); break;
      default: raw = get_raw<std::uint64_t>(); break;
    }
    if (is_signed) {
      const unsigned bits = static_cast<unsigned>(size * 8);
      const bool negative = (raw >> (bits - 1)) & 1u;
      if (negative) return true;
    }
    out = raw;
    return true;
  }

 private:
  // ---- errors -------------------------------------------------------------------------------
  bool fail(const std::string& what) {
    if (!error_.empty()) return false;
    std::string path;
    for (const auto& s : path_) {
      if (s.name) {
        if (!path.empty()) path += '.';
        path += *s.name;
      } else {
        path += "[" + std::to_string(s.index) + "]";
      }
    }
    error_ = (path.empty() ? std::string("<top>") : path) + ": " + what;
    return false;
  }
  std::string at() const { return " at offset " + std::to_string(pos_); }
  std::size_t left() const { return end_ > pos_ ? end_ - pos_ : 0; }
  bool need(std::size_t n, const char* what) {
    if (n <= left()) return true;
    return fail(std::string(what) + " of " + std::to_string(n) + " bytes exceeds the " + std::to_string(left()) +
                " bytes left" + at());
  }

  struct PathGuard {
    PathGuard(std::vector<PathSeg>& p, PathSeg s) : path(p) { path.push_back(s); }
    ~PathGuard() { path.pop_back(); }
    PathGuard(const PathGuard&) = delete;
    PathGuard& operator=(const PathGuard&) = delete;
    std::vector<PathSeg>& path;
  };

  // ---- raw access -----------------------------------------------------------------------------
  bool align(std::size_t size) {
    const std::size_t a = v2_ ? std::min<std::size_t>(size, 4) : size;
    if (a <= 1) return true;
    const std::size_t rel = pos_ - origin_;
    const std::size_t pad = (a - rel % a) % a;
    if (pad > left()) return fail("alignment padding runs past the end" + at());
    pos_ += pad;
    return true;
  }

  template <typename T>
  T get_raw() {
    T v;
    std::memcpy(&v, p_ + pos_, sizeof(T));
    pos_ += sizeof(T);
    if (swap_) v = byteswap(v);
    return v;
  }

  template <typename T>
  static T byteswap(T v) {
    if constexpr (sizeof(T) == 1) {
      return v;
    } else {
      std::array<unsigned char, sizeof(T)> b;
      std::memcpy(b.data(), &v, sizeof(T));
      std::reverse(b.begin(), b.end());
      std::memcpy(&v, b.data(), sizeof(T));
      return v;
    }
  }

  bool u32(std::uint32_t& v, const char* what) {
    if (!align(4) || !need(4, what)) return false;
    v = get_raw<std::uint32_t>();
    return true;
  }

  // A DHEADER: the byte length of what follows, which becomes the new end.
  bool dheader() {
    std::uint32_t len = 0;
    if (!u32(len, "a DHEADER")) return false;
    if (len > left()) {
      pos_ -= 4;
      return fail("DHEADER length " + std::to_string(len) + " exceeds the " + std::to_string(left() - 4) +
                  " bytes left" + at());
    }
    end_ = pos_ + len;
    return true;
  }

  // ---- plain values ---------------------------------------------------------------------------
  static bool numeric(Kind k) { return k != Kind::Bool && k != Kind::Char8 && k != Kind::Enum && is_primitive(k); }

  template <typename T>
  json number_at(std::size_t i) const {
    T v;
    std::memcpy(&v, p_ + pos_ + i * sizeof(T), sizeof(T));
    if (swap_) v = byteswap(v);
    if constexpr (std::is_floating_point_v<T>) {
      return json(static_cast<double>(v));
    } else if constexpr (std::is_signed_v<T>) {
      return json(static_cast<std::int64_t>(v));
    } else {
      return json(static_cast<std::uint64_t>(v));
    }
  }

  template <typename T>
  void numbers(std::size_t n, json& out, bool summary) const {
    if (!summary) {
      out = json::array();
      auto& arr = out.get_ref<json::array_t&>();
      arr.reserve(n);
      for (std::size_t i = 0; i < n; ++i) arr.push_back(number_at<T>(i));
      return;
    }
    json head = json::array();
    for (std::size_t i = 0; i < std::min(n, kHeadCount); ++i) head.push_back(number_at<T>(i));
    T lo{}, hi{};
    bool any = false;
    for (std::size_t i = 0; i < n; ++i) {
      T v;
      std::memcpy(&v, p_ + pos_ + i * sizeof(T), sizeof(T));
      if (swap_) v = byteswap(v);
      if constexpr (std::is_floating_point_v<T>) {
        if (v != v) continue;  // NaN has no place in an order
      }
      if (!any || v < lo) lo = v;
      if (!any || v > hi) hi = v;
      any = true;
    }
    out = {{"length", n}, {"head", std::move(head)}};
    if (any) {
      out["min"] = number_of(lo);
      out["max"] = number_of(hi);
    }
  }

  template <typename T>
  static json number_of(T v) {
    if constexpr (std::is_floating_point_v<T>)
      return json(static_cast<double>(v));
    else if constexpr (std::is_signed_v<T>)
      return json(static_cast<std::int64_t>(v));
    else
      return json(static_cast<std::uint64_t>(v));
  }

  bool one_plain(const Type& t, std::size_t i, json& out) {
    switch (t.kind) {
      case Kind::Bool: {
        const auto b = std::to_integer<unsigned>(p_[pos_ + i]);
        if (b > 1) {
          pos_ += i;
          return fail("boolean value " + std::to_string(b) + " is neither 0 nor 1" + at());
        }
        out = b == 1;
        return true;
      }
      case Kind::Char8: out = char_json(std::to_integer<unsigned char>(p_[pos_ + i])); return true;
      case Kind::Enum: {
        std::int32_t v = 0;
        switch (wire_size(t)) {
          case 1: v = number_at<std::int8_t>(i).get<std::int32_t>(); break;
          case 2: v = number_at<std::int16_t>(i).get<std::int32_t>(); break;
          default: v = number_at<std::int32_t>(i).get<std::int32_t>(); break;
        }
        if (const Enumerator* e = find_enumerator(t, v))
          out = e->name;
        else
          out = v;
        return true;
      }
      default: return false;
    }
  }

  // `n` consecutive primitives or enums, e.g. one scalar, an array's innermost run or a
  // sequence's elements. `counted` says a length came first (so zero elements need no padding).
  bool plain_run(const Type& t, std::size_t n, json* out, bool as_list) {
    const std::size_t size = wire_size(t);
    if (n == 0) {
      if (out) *out = json::array();
      return true;
    }
    if (!align(size)) return false;
    const std::size_t bytes = sat_mul(n, size);
    if (bytes > left()) {
      if (!as_list) return need(bytes, (std::string(kind_name(t.kind)) + " value").c_str());
      return fail(std::to_string(n) + " elements of " + std::to_string(size) + " bytes exceed the " +
                  std::to_string(left()) + " bytes left" + at());
    }
    if (out) {
      const bool summary = as_list && !opt_.full && n > opt_.array_summary_threshold;
      if (!as_list) {
        if (!scalar(t, *out)) return false;
      } else if (numeric(t.kind)) {
        switch (t.kind) {
          case Kind::Octet:
          case Kind::UInt8: numbers<std::uint8_t>(n, *out, summary); break;
          case Kind::Int8: numbers<std::int8_t>(n, *out, summary); break;
          case Kind::Int16: numbers<std::int16_t>(n, *out, summary); break;
          case Kind::UInt16: numbers<std::uint16_t>(n, *out, summary); break;
          case Kind::Int32: numbers<std::int32_t>(n, *out, summary); break;
          case Kind::UInt32: numbers<std::uint32_t>(n, *out, summary); break;
          case Kind::Int64: numbers<std::int64_t>(n, *out, summary); break;
          case Kind::UInt64: numbers<std::uint64_t>(n, *out, summary); break;
          case Kind::Float32: numbers<float>(n, *out, summary); break;
          default: numbers<double>(n, *out, summary); break;
        }
      } else {
        json arr = json::array();
        const std::size_t built = summary ? kHeadCount : n;
        for (std::size_t i = 0; i < n; ++i) {
          json v;
          PathGuard g(path_, {nullptr, i});
          if (!one_plain(t, i, v)) return false;
          if (i < built) arr.push_back(std::move(v));
        }
        if (summary)
          *out = {{"length", n}, {"head", std::move(arr)}};
        else
          *out = std::move(arr);
      }
    } else if (t.kind == Kind::Bool) {
      json ignored;
      for (std::size_t i = 0; i < n; ++i) {
        if (!one_plain(t, i, ignored)) return false;
      }
    }
    pos_ += bytes;
    return true;
  }

  bool scalar(const Type& t, json& out) {
    switch (t.kind) {
      case Kind::Octet:
      case Kind::UInt8: out = number_at<std::uint8_t>(0); return true;
      case Kind::Int8: out = number_at<std::int8_t>(0); return true;
      case Kind::Int16: out = number_at<std::int16_t>(0); return true;
      case Kind::UInt16: out = number_at<std::uint16_t>(0); return true;
      case Kind::Int32: out = number_at<std::int32_t>(0); return true;
      case Kind::UInt32: out = number_at<std::uint32_t>(0); return true;
      case Kind::Int64: out = number_at<std::int64_t>(0); return true;
      case Kind::UInt64: out = number_at<std::uint64_t>(0); return true;
      case Kind::Float32: out = number_at<float>(0); return true;
      case Kind::Float64: out = number_at<double>(0); return true;
      default: return one_plain(t, 0, out);
    }
  }

  // ---- strings --------------------------------------------------------------------------------
  bool string(const Type& t, json* out) {
    std::uint32_t len = 0;
    if (!u32(len, "a string length")) return false;
    if (len > left()) {
      pos_ -= 4;
      return fail("string length " + std::to_string(len) + " exceeds the " + std::to_string(left() - 4) +
                  " bytes left" + at());
    }
    // Some writers send an empty string as length 0, without the terminating NUL.
    if (len == 0) {
      if (out) *out = "";
      return true;
    }
    if (t.bound != 0 && len - 1 > t.bound) {
      pos_ -= 4;
      return fail("string length " + std::to_string(len - 1) + " exceeds its bound " + std::to_string(t.bound) + at());
    }
    const char* chars = reinterpret_cast<const char*>(p_ + pos_);
    if (chars[len - 1] != '\0') return fail("string is not NUL-terminated" + at());
    if (out) *out = sanitize_utf8(chars, len - 1);
    pos_ += len;
    return true;
  }

  // ---- sizes ----------------------------------------------------------------------------------
  // A lower bound of the bytes a value takes, to reject element counts the payload cannot hold.
  std::size_t min_size(const Type& t, int depth) {
    if (depth > kMaxTypeDepth) return 0;
    if (is_plain(t)) return wire_size(t);
    if (auto it = min_size_.find(&t); it != min_size_.end()) return it->second;
    std::size_t s = 0;
    switch (t.kind) {
      case Kind::String: s = 4; break;
      case Kind::Sequence: s = v2_ && t.element && !is_plain(*t.element) ? 8 : 4; break;
      case Kind::Array: {
        std::size_t n = 1;
        for (auto d : t.dims) n = sat_mul(n, d);
        s = t.element ? sat_mul(n, min_size(*t.element, depth + 1)) : 0;
        if (v2_ && t.element && !is_plain(*t.element)) s = sat_add(s, 4);
        break;
      }
      case Kind::Struct:
        if (t.extensibility == Extensibility::Mutable || (v2_ && t.extensibility == Extensibility::Appendable)) {
          s = 4;
        } else {
          for (const auto& m : t.members) {
            s = sat_add(s, m.optional ? (v2_ ? 1 : 4) : m.type ? min_size(*m.type, depth + 1) : 0);
          }
        }
        break;
      default: break;
    }
    min_size_.emplace(&t, s);
    return s;
  }

  bool check_count(const Type& element, std::size_t n, int depth) {
    const std::size_t each = min_size(element, depth + 1);
    if (each == 0) {
      if (n > kMaxZeroSizeElements)
        return fail(std::to_string(n) + " elements of a type that takes no bytes (more than " +
                    std::to_string(kMaxZeroSizeElements) + ")" + at());
      return true;
    }
    if (sat_mul(n, each) > left())
      return fail(std::to_string(n) + " elements of at least " + std::to_string(each) + " bytes exceed the " +
                  std::to_string(left()) + " bytes left" + at());
    return true;
  }

  // ---- sequences and arrays -------------------------------------------------------------------
  bool elements(const Type& e, std::size_t n, json* out, int depth) {
    if (is_plain(e)) return plain_run(e, n, out, true);
    if (!check_count(e, n, depth)) return false;
    const bool summary = !opt_.full && n > opt_.array_summary_threshold;
    json arr = json::array();
    if (out && !summary) arr.get_ref<json::array_t&>().reserve(n);
    for (std::size_t i = 0; i < n; ++i) {
      PathGuard g(path_, {nullptr, i});
      if (out && (!summary || i < kHeadCount)) {
        json v;
        if (!value(e, &v, depth + 1)) return false;
        arr.push_back(std::move(v));
      } else if (!value(e, nullptr, depth + 1)) {
        return false;
      }
    }
    if (out) {
      if (summary)
        *out = {{"length", n}, {"head", std::move(arr)}};
      else
        *out = std::move(arr);
    }
    return true;
  }

  bool sequence(const Type& t, json* out, int depth) {
    if (!t.element) return fail("sequence without an element type");
    const Type& e = *t.element;
    const bool delimited = v2_ && !is_plain(e);
    const std::size_t saved_end = end_;
    if (delimited && !dheader()) return false;
    std::uint32_t n = 0;
    if (!u32(n, "a sequence length")) return false;
    if (t.bound != 0 && n > t.bound) {
      pos_ -= 4;
      return fail("sequence length " + std::to_string(n) + " exceeds its bound " + std::to_string(t.bound) + at());
    }
    if (delimited && !out) {
      pos_ = end_;  // the DHEADER already says how far to skip
    } else if (!elements(e, n, out, depth)) {
      return false;
    }
    if (delimited) {
      pos_ = end_;
      end_ = saved_end;
    }
    return true;
  }

  bool array(const Type& t, json* out, int depth) {
    if (!t.element) return fail("array without an element type");
    const Type& e = *t.element;
    std::size_t total = 1;
    for (auto d : t.dims) total = sat_mul(total, d);
    const bool delimited = v2_ && !is_plain(e);
    const std::size_t saved_end = end_;
    if (delimited && !dheader()) return false;
    if (delimited && !out) {
      pos_ = end_;
    } else {
      if (!is_plain(e) && !check_count(e, total, depth)) return false;
      if (is_plain(e) && sat_mul(total, wire_size(e)) > left() + 8)
        return fail("an array of " + std::to_string(total) + " elements of " + std::to_string(wire_size(e)) +
                    " bytes exceeds the " + std::to_string(left()) + " bytes left" + at());
      if (!array_level(t, 0, out, depth)) return false;
    }
    if (delimited) {
      pos_ = end_;
      end_ = saved_end;
    }
    return true;
  }

  bool array_level(const Type& t, std::size_t level, json* out, int depth) {
    if (t.dims.empty()) return elements(*t.element, 1, out, depth);
    const std::size_t n = t.dims[level];
    if (level + 1 == t.dims.size()) return elements(*t.element, n, out, depth);
    const bool summary = !opt_.full && n > opt_.array_summary_threshold;
    json arr = json::array();
    for (std::size_t i = 0; i < n; ++i) {
      PathGuard g(path_, {nullptr, i});
      json v;
      const bool build = out && (!summary || i < kHeadCount);
      if (!array_level(t, level + 1, build ? &v : nullptr, depth)) return false;
      if (build) arr.push_back(std::move(v));
    }
    if (out) {
      if (summary)
        *out = {{"length", n}, {"head", std::move(arr)}};
      else
        *out = std::move(arr);
    }
    return true;
  }

  // ---- structs --------------------------------------------------------------------------------
  bool fill_default(const Member& m, json* out) {
    if (!out) return true;
    if (m.optional) {
      (*out)[m.name] = nullptr;
      return true;
    }
    json v;
    if (!default_of(*m.type, v, 0)) return fail("member " + m.name + " was not sent and its default is too large");
    (*out)[m.name] = std::move(v);
    return true;
  }

  bool default_of(const Type& t, json& out, int depth) {
    if (depth > kMaxTypeDepth || default_budget_ == 0) return false;
    --default_budget_;
    switch (t.kind) {
      case Kind::Bool: out = false; return true;
      case Kind::Char8: out = std::string(1, '\0'); return true;
      case Kind::Float32:
      case Kind::Float64: out = 0.0; return true;
      case Kind::String: out = ""; return true;
      case Kind::Sequence: out = json::array(); return true;
      case Kind::Enum:
        if (t.enumerators.empty())
          out = 0;
        else
          out = t.enumerators.front().name;
        return true;
      case Kind::Struct:
        out = json::object();
        for (const auto& m : t.members) {
          if (m.optional || !m.type) {
            out[m.name] = nullptr;
            continue;
          }
          if (!default_of(*m.type, out[m.name], depth + 1)) return false;
        }
        return true;
      case Kind::Array: return t.element && default_array(t, 0, out, depth);
      default: out = 0; return true;
    }
  }

  bool default_array(const Type& t, std::size_t level, json& out, int depth) {
    if (t.dims.empty()) return default_of(*t.element, out, depth + 1);
    const std::size_t n = t.dims[level];
    const bool summary = !opt_.full && n > opt_.array_summary_threshold;
    json arr = json::array();
    for (std::size_t i = 0; i < (summary ? kHeadCount : n); ++i) {
      json v;
      const bool ok =
          level + 1 == t.dims.size() ? default_of(*t.element, v, depth + 1) : default_array(t, level + 1, v, depth);
      if (!ok) return false;
      arr.push_back(std::move(v));
    }
    if (summary) {
      out = {{"length", n}, {"head", std::move(arr)}};
      if (level + 1 == t.dims.size() && numeric(t.element->kind)) {
        out["min"] = 0;
        out["max"] = 0;
      }
    } else {
      out = std::move(arr);
    }
    return true;
  }

  // The XCDR1 member header of an optional member: a parameter id and length, 0 when absent.
  // It also restarts the alignment at the value, as parameter lists do.
  bool optional_header(const Member& m, bool& present) {
    present = false;
    if (v2_) {
      if (!need(1, "an optional member's presence flag")) return false;
      const auto flag = std::to_integer<unsigned>(p_[pos_]);
      if (flag > 1) return fail("presence flag " + std::to_string(flag) + " is neither 0 nor 1" + at());
      ++pos_;
      present = flag == 1;
      return true;
    }
    std::size_t len = 0;
    std::uint32_t id = 0;
    bool end_marker = false;
    if (!param_header(id, len, end_marker)) return false;
    (void)m;
    if (end_marker) return fail("unexpected parameter list end" + at());
    if (len > left())
      return fail("member length " + std::to_string(len) + " exceeds the " + std::to_string(left()) + " bytes left" +
                  at());
    present = len != 0;
    origin_ = pos_;
    end_ = pos_ + len;
    return true;
  }

  bool member(const Member& m, json* out, int depth) {
    PathGuard g(path_, {&m.name, 0});
    if (!m.type) return fail("member without a type");
    if (!m.optional) return value(*m.type, out ? &(*out)[m.name] : nullptr, depth + 1);
    const std::size_t saved_end = end_, saved_origin = origin_;
    bool present = false;
    if (!optional_header(m, present)) return false;
    if (!present) {
      if (out) (*out)[m.name] = nullptr;
    } else if (!value(*m.type, out ? &(*out)[m.name] : nullptr, depth + 1)) {
      return false;
    }
    if (!v2_) {
      pos_ = end_;
      end_ = saved_end;
      origin_ = saved_origin;
    }
    return true;
  }

  bool structure(const Type& t, json* out, int depth) {
    if (out) *out = json::object();
    if (t.extensibility == Extensibility::Mutable) {
      const bool ok =
          v2_ ? mutable2(t, out, depth, kSaturated, nullptr) : param_list(t, out, depth, kSaturated, nullptr);
      // Members come in the writer's order; people read them in the declared order.
      if (ok && out) {
        json ordered = json::object();
        for (const auto& m : t.members)
          if (auto it = out->find(m.name); it != out->end()) ordered[m.name] = std::move(*it);
        *out = std::move(ordered);
      }
      return ok;
    }
    const bool delimited = v2_ && t.extensibility == Extensibility::Appendable;
    const std::size_t saved_end = end_;
    if (delimited) {
      if (!dheader()) return false;
      if (!out) {
        pos_ = end_;
        end_ = saved_end;
        return true;
      }
    }
    for (const auto& m : t.members) {
      // An older appendable writer sends fewer members; the rest keep their defaults.
      if (delimited && pos_ >= end_) {
        if (!fill_default(m, out)) return false;
        continue;
      }
      if (!member(m, out, depth)) return false;
    }
    if (delimited) {
      pos_ = end_;  // a newer writer's extra members
      end_ = saved_end;
    }
    return true;
  }

  const Member* member_by_id(const Type& t, std::uint32_t id, std::size_t& index) const {
    for (std::size_t i = 0; i < t.members.size(); ++i) {
      if (t.members[i].id == id) {
        index = i;
        return &t.members[i];
      }
    }
    return nullptr;
  }

  // XCDR2 mutable: DHEADER, then EMHEADER + member for each member sent, in any order.
  // With `want` set, stops at that member's value (FieldPath) and reports whether it was sent.
  bool mutable2(const Type& t, json* out, int depth, std::size_t want, bool* found) {
    const std::size_t saved_end = end_;
    if (!dheader()) return false;
    const std::size_t struct_end = end_;
    if (!out && !found) {
      pos_ = struct_end;
      end_ = saved_end;
      return true;
    }
    std::vector<bool> seen(out ? t.members.size() : 0, false);
    while (pos_ < struct_end) {
      if (!align(4)) return false;
      if (pos_ >= struct_end) break;  // padding after the last member
      std::uint32_t em = 0;
      if (!u32(em, "an EMHEADER")) return false;
      const bool must = (em >> 31) != 0;
      const unsigned lc = (em >> 28) & 7u;
      const std::uint32_t id = em & 0x0fffffffu;
      std::size_t len = 0;
      std::size_t start = pos_;
      if (lc < 4) {
        len = std::size_t{1} << lc;
      } else {
        std::uint32_t next = 0;
        if (!u32(next, "an EMHEADER's NEXTINT")) return false;
        if (lc == 4) {
          len = next;
          start = pos_;
        } else {
          len = sat_add(sat_mul(next, std::size_t{1} << (lc - 4)), 4);
        }
      }
      if (len > struct_end - start) {
        pos_ = start;
        return fail("member id " + std::to_string(id) + " length " + std::to_string(len) + " exceeds the " +
                    std::to_string(struct_end - start) + " bytes left" + at());
      }
      std::size_t index = 0;
      const Member* m = member_by_id(t, id, index);
      if (!m) {
        if (must) {
          pos_ = start;
          return fail("unknown must-understand member id " + std::to_string(id) + " (EMHEADER " + hex32(em) + ")" +
                      at());
        }
        pos_ = start + len;
        continue;
      }
      if (index == want) {
        pos_ = start;
        end_ = start + len;
        *found = true;
        return true;
      }
      pos_ = start;
      end_ = start + len;
      {
        PathGuard g(path_, {&m->name, 0});
        if (!m->type) return fail("member without a type");
        if (!value(*m->type, out ? &(*out)[m->name] : nullptr, depth + 1)) return false;
      }
      pos_ = start + len;
      end_ = struct_end;
      if (out) seen[index] = true;
    }
    if (found) return true;  // the member was not sent
    if (out) {
      for (std::size_t i = 0; i < t.members.size(); ++i) {
        if (!seen[i] && !fill_default(t.members[i], out)) return false;
      }
    }
    pos_ = struct_end;
    end_ = saved_end;
    return true;
  }

  // An XCDR1 parameter header: short (uint16 id, uint16 length) or extended (PID_EXTENDED,
  // then uint32 id and length). Ids carry the must-understand flag 0x4000, masked here.
  bool param_header(std::uint32_t& id, std::size_t& len, bool& end_marker) {
    if (!align(4) || !need(4, "a parameter header")) return false;
    const auto pid = get_raw<std::uint16_t>();
    const auto plen = get_raw<std::uint16_t>();
    end_marker = false;
    const std::uint32_t bare = pid & 0x3fffu;
    if (bare == 0x3f02u) {
      end_marker = true;
      return true;
    }
    if (bare == 0x3f01u) {
      if (plen != 8) return fail("PID_EXTENDED with length " + std::to_string(plen) + " instead of 8" + at());
      if (!need(8, "an extended parameter header")) return false;
      id = get_raw<std::uint32_t>() & 0x0fffffffu;
      len = get_raw<std::uint32_t>();
      return true;
    }
    id = bare;
    len = plen;
    return true;
  }

  // XCDR1 mutable: a parameter list ended by PID_LIST_END; each value's alignment restarts.
  bool param_list(const Type& t, json* out, int depth, std::size_t want, bool* found) {
    std::vector<bool> seen(out ? t.members.size() : 0, false);
    const std::size_t saved_end = end_, saved_origin = origin_;
    while (true) {
      if (pos_ >= end_) break;  // no PID_LIST_END: tolerated at the very end
      std::uint32_t id = 0;
      std::size_t len = 0;
      bool end_marker = false;
      if (!param_header(id, len, end_marker)) return false;
      if (end_marker) break;
      if (id == 0x3f03u) {  // PID_IGNORE
        if (!need(len, "an ignored parameter")) return false;
        pos_ += len;
        continue;
      }
      if (len > left())
        return fail("member id " + std::to_string(id) + " length " + std::to_string(len) + " exceeds the " +
                    std::to_string(left()) + " bytes left" + at());
      const std::size_t start = pos_;
      std::size_t index = 0;
      const Member* m = member_by_id(t, id, index);
      if (!m) {
        pos_ = start + len;
        continue;
      }
      origin_ = start;
      end_ = start + len;
      if (index == want) {
        *found = true;
        return true;
      }
      {
        PathGuard g(path_, {&m->name, 0});
        if (!m->type) return fail("member without a type");
        if (!value(*m->type, out ? &(*out)[m->name] : nullptr, depth + 1)) return false;
      }
      pos_ = start + len;
      end_ = saved_end;
      origin_ = saved_origin;
      if (out) seen[index] = true;
    }
    origin_ = saved_origin;
    if (found) return true;
    if (out) {
      for (std::size_t i = 0; i < t.members.size(); ++i) {
        if (!seen[i] && !fill_default(t.members[i], out)) return false;
      }
    }
    return true;
  }

  const std::byte* p_;
  std::size_t pos_ = 0;
  std::size_t end_;
  std::size_t origin_ = 0;
  bool swap_;
  bool v2_;
  const DecodeOptions& opt_;
  std::size_t default_budget_;
  std::string error_;
  std::vector<PathSeg> path_;
  std::map<const Type*, std::size_t> min_size_;
};

struct Encapsulation {
  bool little = true;
  bool xcdr2 = false;
};

std::optional<Encapsulation> encapsulation(std::span<const std::byte> payload, std::string& error) {
  if (payload.size() < 4) {
    error = "<top>: payload of " + std::to_string(payload.size()) + " bytes has no 4-byte encapsulation header";
    return std::nullopt;
  }
  const unsigned id = (std::to_integer<unsigned>(payload[0]) << 8) | std::to_integer<unsigned>(payload[1]);
  if (id > 0x000b || id == 4 || id == 5) {
    error = "<top>: unsupported encapsulation identifier " + hex32(id).replace(2, 4, "");
    return std::nullopt;
  }
  return Encapsulation{(id & 1u) != 0, id >= 6};
}

bool resolve_path(const Type& type, std::string_view dotted, std::vector<std::size_t>& members, std::string& error) {
  const Type* t = &type;
  std::size_t start = 0;
  while (true) {
    const auto dot = dotted.find('.', start);
    const std::string_view name = dotted.substr(start, dot == std::string_view::npos ? dotted.npos : dot - start);
    if (t->kind != Kind::Struct) {
      error = "'" + std::string(dotted.substr(0, start ? start - 1 : 0)) + "' is not a struct";
      return false;
    }
    bool found = false;
    for (std::size_t i = 0; i < t->members.size(); ++i) {
      if (t->members[i].name == name && t->members[i].type) {
        members.push_back(i);
        t = t->members[i].type.get();
        found = true;
        break;
      }
    }
    if (!found) {
      error = "no member '" + std::string(name) + "' in " + (t->name.empty() ? std::string("the type") : t->name);
      return false;
    }
    if (dot == std::string_view::npos) break;
    start = dot + 1;
    if (members.size() > static_cast<std::size_t>(kMaxTypeDepth)) {
      error = "path too deep";
      return false;
    }
  }
  const Kind k = t->kind;
  if (!(is_primitive(k) || k == Kind::Enum) || k == Kind::Float32 || k == Kind::Float64 || k == Kind::Char8) {
    error = "'" + std::string(dotted) + "' is a " + std::string(kind_name(k)) + ", not an integer";
    return false;
  }
  return true;
}

}  // namespace

DecodeResult decode(const Type& type, std::span<const std::byte> payload, const DecodeOptions& options) {
  DecodeResult r;
  const auto enc = encapsulation(payload, r.error);
  if (!enc) return r;
  Reader reader(payload.data() + 4, payload.size() - 4, enc->little, enc->xcdr2, options);
  json value;
  if (!reader.value(type, &value, 0)) {
    r.error = reader.error();
    r.bytes_used = 4 + reader.pos();
    return r;
  }
  r.value = std::move(value);
  r.bytes_used = 4 + reader.pos();
  return r;
}

nlohmann::ordered_json default_value(const Type& type, const DecodeOptions& options) {
  Reader reader(nullptr, 0, true, false, options);
  json v;
  if (!reader.make_default(type, v, 0)) return nullptr;
  return v;
}

std::optional<FieldPath> FieldPath::compile(const Type& type, std::string_view dotted_path, std::string* error) {
  FieldPath f;
  f.root_ = &type;
  std::string e;
  if (!resolve_path(type, dotted_path, f.members_, e)) {
    if (error) *error = e;
    return std::nullopt;
  }
  return f;
}

std::optional<std::uint64_t> FieldPath::read(std::span<const std::byte> payload) const {
  std::string error;
  const auto enc = encapsulation(payload, error);
  if (!enc || !root_) return std::nullopt;
  static const DecodeOptions options;
  Reader reader(payload.data() + 4, payload.size() - 4, enc->little, enc->xcdr2, options);
  const Type* t = root_;
  int depth = 0;
  for (std::size_t index : members_) {
    bool present = false;
    if (!reader.seek_member(*t, index, present, depth) || !present) return std::nullopt;
    t = t->members[index].type.get();
    ++depth;
  }
  std::optional<std::uint64_t> v;
  if (!reader.read_integer(*t, v)) return std::nullopt;
  return v;
}

namespace {

bool has_key_member(const Type& t) {
  return std::any_of(t.members.begin(), t.members.end(), [](const Member& m) { return m.key; });
}

// The leaves are collected in the order the key-only struct declares them, so both readings
// build the same object.
TypeRef key_members_of(const Type& t, std::vector<std::size_t>& chain, std::vector<const std::string*>& names,
                       std::vector<std::vector<std::size_t>>& leaf_chains,
                       std::vector<std::vector<const std::string*>>& leaf_names, int depth) {
  auto k = std::make_shared<Type>(t);
  k->members.clear();
  for (std::size_t i = 0; i < t.members.size(); ++i) {
    const Member& m = t.members[i];
    if (!m.key || !m.type) continue;
    Member km = m;
    chain.push_back(i);
    names.push_back(&m.name);
    if (m.type->kind == Kind::Struct && has_key_member(*m.type) && depth < kMaxTypeDepth) {
      km.type = key_members_of(*m.type, chain, names, leaf_chains, leaf_names, depth + 1);
    } else {
      leaf_chains.push_back(chain);
      leaf_names.push_back(names);
    }
    chain.pop_back();
    names.pop_back();
    k->members.push_back(std::move(km));
  }
  return k;
}

}  // namespace

std::optional<InstanceKey> InstanceKey::compile(TypeRef type) {
  if (!type || type->kind != Kind::Struct || !has_key_member(*type)) return std::nullopt;
  InstanceKey k;
  std::vector<std::size_t> chain;
  std::vector<const std::string*> names;
  std::vector<std::vector<std::size_t>> chains;
  std::vector<std::vector<const std::string*>> leaf_names;
  k.key_type_ = key_members_of(*type, chain, names, chains, leaf_names, 0);
  for (std::size_t i = 0; i < chains.size(); ++i) k.leaves_.push_back({std::move(chains[i]), std::move(leaf_names[i])});
  k.type_ = std::move(type);
  return k;
}

std::optional<std::string> InstanceKey::read(std::span<const std::byte> payload, bool key_only) const {
  // Keys are compared whole: nothing is summarised.
  static const DecodeOptions options{.array_summary_threshold = 0, .full = true};
  std::string error;
  const auto enc = encapsulation(payload, error);
  if (!enc || !type_) return std::nullopt;
  if (key_only) {
    Reader reader(payload.data() + 4, payload.size() - 4, enc->little, enc->xcdr2, options);
    json value;
    if (!reader.value(*key_type_, &value, 0)) return std::nullopt;
    return value.dump();
  }
  json key = json::object();
  for (const Leaf& leaf : leaves_) {
    Reader reader(payload.data() + 4, payload.size() - 4, enc->little, enc->xcdr2, options);
    const Type* t = type_.get();
    json* at = &key;
    int depth = 0;
    for (std::size_t i = 0; i < leaf.members.size(); ++i) {
      bool present = false;
      if (!reader.seek_member(*t, leaf.members[i], present, depth) || !present) return std::nullopt;
      t = t->members[leaf.members[i]].type.get();
      at = &(*at)[*leaf.names[i]];
      ++depth;
    }
    if (!reader.value(*t, at, depth)) return std::nullopt;
  }
  return key.dump();
}

std::optional<std::uint64_t> read_unsigned_field(const Type& type, std::span<const std::byte> payload,
                                                 std::string_view dotted_path) {
  const auto path = FieldPath::compile(type, dotted_path);
  if (!path) return std::nullopt;
  return path->read(payload);
}

}  // namespace mitori::dyn
