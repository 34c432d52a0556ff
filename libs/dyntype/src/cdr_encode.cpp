#include "mitori/dyntype/cdr.hpp"

#include <cmath>
#include <cstring>
#include <limits>
#include <utility>

namespace mitori::dyn {
namespace {

using json = nlohmann::ordered_json;

std::string json_kind(const json& j) {
  if (j.is_number_float()) return "a floating-point number";
  if (j.is_number()) return "an integer";
  if (j.is_boolean()) return "a boolean";
  if (j.is_string()) return "a string";
  if (j.is_array()) return "an array";
  if (j.is_object()) return "an object";
  return "null";
}

struct Range {
  std::int64_t lo;
  std::uint64_t hi;
};

Range range_of(Kind k) {
  switch (k) {
    case Kind::Octet:
    case Kind::UInt8: return {0, 0xffu};
    case Kind::Int8: return {-128, 127};
    case Kind::Int16: return {-32768, 32767};
    case Kind::UInt16: return {0, 0xffffu};
    case Kind::Int32: return {std::numeric_limits<std::int32_t>::min(), std::numeric_limits<std::int32_t>::max()};
    case Kind::UInt32: return {0, std::numeric_limits<std::uint32_t>::max()};
    case Kind::Int64:
      return {std::numeric_limits<std::int64_t>::min(),
              static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max())};
    default: return {0, std::numeric_limits<std::uint64_t>::max()};
  }
}

class Writer {
 public:
  explicit Writer(bool xcdr2) : v2_(xcdr2) { buf_.assign(4, std::byte{0}); }

  std::vector<std::byte>& bytes() { return buf_; }
  const std::string& error() const { return error_; }

  // j == nullptr writes the default value.
  bool value(const Type& t, const json* j, int depth) {
    if (depth > kMaxTypeDepth) return fail("type nested deeper than " + std::to_string(kMaxTypeDepth));
    if (j && j->is_null()) j = nullptr;
    switch (t.kind) {
      case Kind::Bool:
        if (j && !j->is_boolean()) return wrong("a boolean", *j);
        put(j && j->get<bool>() ? 1u : 0u, 1);
        return true;
      case Kind::Char8: return character(j);
      case Kind::Float32:
      case Kind::Float64: return floating(t.kind, j);
      case Kind::String: return string(t, j);
      case Kind::Enum: return enumeration(t, j);
      case Kind::Struct: return structure(t, j, depth);
      case Kind::Sequence: return sequence(t, j, depth);
      case Kind::Array: return array(t, j, depth);
      default: return integer(t.kind, j);
    }
  }

 private:
  // ---- errors ---------------------------------------------------------------------------------
  bool fail(const std::string& what) {
    if (!error_.empty()) return false;
    std::string path;
    for (const auto& s : path_) {
      if (s.first) {
        if (!path.empty()) path += '.';
        path += *s.first;
      } else {
        path += "[" + std::to_string(s.second) + "]";
      }
    }
    error_ = (path.empty() ? std::string("<top>") : path) + ": " + what;
    return false;
  }
  bool wrong(const std::string& expected, const json& j) {
    return fail("expected " + expected + ", got " + json_kind(j));
  }
  struct PathGuard {
    PathGuard(std::vector<std::pair<const std::string*, std::size_t>>& p, const std::string* n, std::size_t i)
        : path(p) {
      path.emplace_back(n, i);
    }
    ~PathGuard() { path.pop_back(); }
    PathGuard(const PathGuard&) = delete;
    PathGuard& operator=(const PathGuard&) = delete;
    std::vector<std::pair<const std::string*, std::size_t>>& path;
  };

  // ---- raw output -----------------------------------------------------------------------------
  void align(std::size_t size) {
    const std::size_t a = v2_ ? std::min<std::size_t>(size, 4) : size;
    if (a <= 1) return;
    const std::size_t rel = buf_.size() - origin_;
    buf_.resize(buf_.size() + (a - rel % a) % a, std::byte{0});
  }
  // Little endian, whatever the host.
  void put(std::uint64_t v, std::size_t size) {
    align(size);
    for (std::size_t i = 0; i < size; ++i) buf_.push_back(static_cast<std::byte>((v >> (8 * i)) & 0xffu));
  }
  std::size_t reserve4() {
    put(0, 4);
    return buf_.size() - 4;
  }
  void patch4(std::size_t at, std::uint32_t v) {
    for (std::size_t i = 0; i < 4; ++i) buf_[at + i] = static_cast<std::byte>((v >> (8 * i)) & 0xffu);
  }
  void patch2(std::size_t at, std::uint16_t v) {
    buf_[at] = static_cast<std::byte>(v & 0xffu);
    buf_[at + 1] = static_cast<std::byte>(v >> 8);
  }
  bool length_since(std::size_t start, std::uint32_t& len) {
    const std::size_t n = buf_.size() - start;
    if (n > std::numeric_limits<std::uint32_t>::max()) return fail("value larger than 4 GiB");
    len = static_cast<std::uint32_t>(n);
    return true;
  }

  // ---- scalars --------------------------------------------------------------------------------
  bool integer(Kind k, const json* j) {
    const Range r = range_of(k);
    const std::size_t size = wire_size(*primitive(k));
    if (!j) {
      put(0, size);
      return true;
    }
    std::uint64_t bits = 0;
    const auto out_of_range = [&](const std::string& v) {
      return fail(v + " is out of the " + std::string(kind_name(k)) + " range");
    };
    if (j->is_number_unsigned()) {
      const auto u = j->get<std::uint64_t>();
      if (u > r.hi) return out_of_range(std::to_string(u));
      bits = u;
    } else if (j->is_number_integer()) {
      const auto i = j->get<std::int64_t>();
      if (i < r.lo || (i > 0 && static_cast<std::uint64_t>(i) > r.hi)) return out_of_range(std::to_string(i));
      bits = static_cast<std::uint64_t>(i);
    } else if (j->is_number_float()) {
      const double d = j->get<double>();
      if (!std::isfinite(d) || std::floor(d) != d) return fail("expected an integer, got " + j->dump());
      if (d < static_cast<double>(r.lo) || d >= std::ldexp(static_cast<double>(r.hi / 2 + 1), 1))
        return out_of_range(j->dump());
      bits = d < 0 ? static_cast<std::uint64_t>(static_cast<std::int64_t>(d)) : static_cast<std::uint64_t>(d);
    } else {
      return wrong("an integer", *j);
    }
    put(bits, size);
    return true;
  }

  bool floating(Kind k, const json* j) {
    double d = 0;
    if (j) {
      if (j->is_number()) {
        d = j->get<double>();
      } else if (j->is_string()) {
        const auto& s = j->get_ref<const std::string&>();
        if (s == "nan" || s == "NaN")
          d = std::numeric_limits<double>::quiet_NaN();
        else if (s == "inf" || s == "Infinity")
          d = std::numeric_limits<double>::infinity();
        else if (s == "-inf" || s == "-Infinity")
          d = -std::numeric_limits<double>::infinity();
        else
          return fail("expected a number (or \"nan\", \"inf\", \"-inf\"), got \"" + s + "\"");
      } else {
        return wrong("a number", *j);
      }
    }
    if (k == Kind::Float32) {
      if (std::isfinite(d) && std::fabs(d) > static_cast<double>(std::numeric_limits<float>::max()))
        return fail(j->dump() + " is out of the float range");
      const float f = static_cast<float>(d);
      std::uint32_t bits = 0;
      std::memcpy(&bits, &f, 4);
      put(bits, 4);
    } else {
      std::uint64_t bits = 0;
      std::memcpy(&bits, &d, 8);
      put(bits, 8);
    }
    return true;
  }

  bool character(const json* j) {
    unsigned code = 0;
    if (j) {
      if (j->is_number_integer() || j->is_number_unsigned()) {
        const auto i = j->get<std::int64_t>();
        if (i < 0 || i > 255) return fail(std::to_string(i) + " is out of the char range 0 .. 255");
        code = static_cast<unsigned>(i);
      } else if (j->is_string()) {
        const auto& s = j->get_ref<const std::string&>();
        const auto b = [&](std::size_t i) { return static_cast<unsigned char>(s[i]); };
        if (s.size() == 1 && b(0) < 0x80)
          code = b(0);
        else if (s.size() == 2 && (b(0) == 0xc2 || b(0) == 0xc3) && (b(1) & 0xc0) == 0x80)
          code = ((b(0) & 0x1fu) << 6) | (b(1) & 0x3fu);
        else
          return fail("expected one character of Latin-1, got \"" + s + "\"");
      } else {
        return wrong("a one-character string", *j);
      }
    }
    put(code, 1);
    return true;
  }

  bool string(const Type& t, const json* j) {
    static const std::string empty;
    if (j && !j->is_string()) return wrong("a string", *j);
    const std::string& s = j ? j->get_ref<const std::string&>() : empty;
    if (t.bound != 0 && s.size() > t.bound)
      return fail("string of " + std::to_string(s.size()) + " bytes exceeds its bound " + std::to_string(t.bound));
    if (s.find('\0') != std::string::npos) return fail("string contains a NUL character");
    if (s.size() >= std::numeric_limits<std::uint32_t>::max()) return fail("string too long");
    put(s.size() + 1, 4);
    const auto* p = reinterpret_cast<const std::byte*>(s.data());
    buf_.insert(buf_.end(), p, p + s.size());
    buf_.push_back(std::byte{0});
    return true;
  }

  bool enumeration(const Type& t, const json* j) {
    std::int32_t v = t.enumerators.empty() ? 0 : t.enumerators.front().value;
    if (j) {
      if (j->is_string()) {
        const Enumerator* e = find_enumerator(t, std::string_view(j->get_ref<const std::string&>()));
        if (!e) return fail("'" + j->get<std::string>() + "' is not an enumerator of " + t.name);
        v = e->value;
      } else if (j->is_number_integer() || j->is_number_unsigned()) {
        const bool fits = j->is_number_integer()
                              ? j->get<std::int64_t>() >= std::numeric_limits<std::int32_t>::min() &&
                                    j->get<std::int64_t>() <= std::numeric_limits<std::int32_t>::max()
                              : j->get<std::uint64_t>() <= 0x7fffffffu;
        if (!fits || !find_enumerator(t, static_cast<std::int32_t>(j->get<std::int64_t>())))
          return fail(j->dump() + " is not a value of " + t.name);
        v = static_cast<std::int32_t>(j->get<std::int64_t>());
      } else {
        return wrong("an enumerator name or value", *j);
      }
    }
    const std::size_t size = wire_size(t);
    const std::uint64_t mask = size == 4 ? 0xffffffffu : size == 2 ? 0xffffu : 0xffu;
    put(static_cast<std::uint64_t>(static_cast<std::int64_t>(v)) & mask, size);
    return true;
  }

  // ---- aggregates -----------------------------------------------------------------------------
  bool sequence(const Type& t, const json* j, int depth) {
    if (!t.element) return fail("sequence without an element type");
    if (j && !j->is_array()) return wrong("an array", *j);
    const std::size_t n = j ? j->size() : 0;
    if (t.bound != 0 && n > t.bound)
      return fail("sequence of " + std::to_string(n) + " elements exceeds its bound " + std::to_string(t.bound));
    const bool delimited = v2_ && !is_plain(*t.element);
    std::size_t dh = 0;
    if (delimited) dh = reserve4();
    put(n, 4);
    for (std::size_t i = 0; i < n; ++i) {
      PathGuard g(path_, nullptr, i);
      if (!value(*t.element, &(*j)[i], depth + 1)) return false;
    }
    return !delimited || close_dheader(dh);
  }

  bool close_dheader(std::size_t dh) {
    std::uint32_t len = 0;
    if (!length_since(dh + 4, len)) return false;
    patch4(dh, len);
    return true;
  }

  bool array(const Type& t, const json* j, int depth) {
    if (!t.element) return fail("array without an element type");
    const bool delimited = v2_ && !is_plain(*t.element);
    std::size_t dh = 0;
    if (delimited) dh = reserve4();
    if (!array_level(t, 0, j, depth)) return false;
    return !delimited || close_dheader(dh);
  }

  bool array_level(const Type& t, std::size_t level, const json* j, int depth) {
    if (t.dims.empty()) return value(*t.element, j, depth + 1);
    const std::size_t n = t.dims[level];
    if (j && !j->is_array()) return wrong("an array of " + std::to_string(n), *j);
    if (j && j->size() != n)
      return fail("expected " + std::to_string(n) + " elements, got " + std::to_string(j->size()));
    for (std::size_t i = 0; i < n; ++i) {
      PathGuard g(path_, nullptr, i);
      const json* e = j ? &(*j)[i] : nullptr;
      const bool ok =
          level + 1 == t.dims.size() ? value(*t.element, e, depth + 1) : array_level(t, level + 1, e, depth);
      if (!ok) return false;
    }
    return true;
  }

  static const json* member_json(const json* j, const Member& m) {
    if (!j) return nullptr;
    const auto it = j->find(m.name);
    if (it == j->end() || it->is_null()) return nullptr;
    return &*it;
  }

  bool structure(const Type& t, const json* j, int depth) {
    if (j && !j->is_object()) return wrong("an object", *j);
    if (j) {
      for (auto it = j->begin(); it != j->end(); ++it) {
        if (!find_member(t, it.key())) {
          const std::string key = it.key();
          PathGuard g(path_, &key, 0);
          return fail("no such member in " + (t.name.empty() ? std::string("the struct") : t.name));
        }
      }
    }
    if (t.extensibility == Extensibility::Mutable) return v2_ ? mutable2(t, j, depth) : param_list(t, j, depth);
    const bool delimited = v2_ && t.extensibility == Extensibility::Appendable;
    std::size_t dh = 0;
    if (delimited) dh = reserve4();
    for (const auto& m : t.members) {
      PathGuard g(path_, &m.name, 0);
      if (!m.type) return fail("member without a type");
      const json* mj = member_json(j, m);
      if (!m.optional) {
        if (!value(*m.type, mj, depth + 1)) return false;
      } else if (v2_) {
        put(mj ? 1u : 0u, 1);
        if (mj && !value(*m.type, mj, depth + 1)) return false;
      } else if (!parameter(m, mj, depth, false)) {
        return false;
      }
    }
    return !delimited || close_dheader(dh);
  }

  // One XCDR1 parameter: header, then the value with its alignment restarted; an absent
  // optional member is a header with length 0.
  bool parameter(const Member& m, const json* mj, int depth, bool in_list) {
    align(4);
    const bool extended = m.id >= 0x3f00u;
    const std::uint16_t flags = m.key ? 0x4000u : 0;
    std::size_t len_at = 0;
    if (extended) {
      put(0x3f01u | 0x4000u, 2);
      put(8, 2);
      put(m.id, 4);
      len_at = reserve4();
    } else {
      put(static_cast<std::uint16_t>(m.id | flags), 2);
      len_at = buf_.size();
      put(0, 2);
    }
    const std::size_t saved_origin = origin_;
    const std::size_t start = buf_.size();
    origin_ = start;
    if (mj || in_list) {
      if (!value(*m.type, mj, depth + 1)) return false;
      align(4);  // parameter lengths are multiples of 4
    }
    origin_ = saved_origin;
    std::uint32_t len = 0;
    if (!length_since(start, len)) return false;
    if (extended) {
      patch4(len_at, len);
    } else {
      if (len > 0xffffu)
        return fail("member of " + std::to_string(len) + " bytes does not fit an XCDR1 parameter; use XCDR2");
      patch2(len_at, static_cast<std::uint16_t>(len));
    }
    return true;
  }

  bool param_list(const Type& t, const json* j, int depth) {
    for (const auto& m : t.members) {
      PathGuard g(path_, &m.name, 0);
      if (!m.type) return fail("member without a type");
      const json* mj = member_json(j, m);
      if (m.optional && !mj) continue;
      if (!parameter(m, mj, depth, true)) return false;
    }
    align(4);
    put(0x3f02u, 2);
    put(0, 2);
    return true;
  }

  bool mutable2(const Type& t, const json* j, int depth) {
    const std::size_t dh = reserve4();
    for (const auto& m : t.members) {
      PathGuard g(path_, &m.name, 0);
      if (!m.type) return fail("member without a type");
      const json* mj = member_json(j, m);
      if (m.optional && !mj) continue;
      if (m.id > 0x0fffffffu) return fail("member id " + std::to_string(m.id) + " does not fit an EMHEADER");
      const std::uint32_t must = m.key ? 0x80000000u : 0;
      const std::size_t em = reserve4();
      const std::size_t size = is_plain(*m.type) ? wire_size(*m.type) : 0;
      if (size != 0) {
        const std::uint32_t lc = size == 1 ? 0 : size == 2 ? 1 : size == 4 ? 2 : 3;
        if (!value(*m.type, mj, depth + 1)) return false;
        patch4(em, must | (lc << 28) | m.id);
      } else {
        const std::size_t next = reserve4();
        if (!value(*m.type, mj, depth + 1)) return false;
        std::uint32_t len = 0;
        if (!length_since(next + 4, len)) return false;
        patch4(next, len);
        patch4(em, must | (4u << 28) | m.id);
      }
    }
    return close_dheader(dh);
  }

  std::vector<std::byte> buf_;
  std::size_t origin_ = 4;  // alignment counts from the byte after the encapsulation header
  bool v2_;
  std::string error_;
  std::vector<std::pair<const std::string*, std::size_t>> path_;
};

}  // namespace

Encoding default_encoding(const Type& type) {
  return type.kind == Kind::Struct && type.extensibility != Extensibility::Final ? Encoding::Xcdr2 : Encoding::Xcdr1;
}

EncodeResult encode(const Type& type, const nlohmann::ordered_json& value, Encoding encoding) {
  EncodeResult r;
  const bool v2 = encoding == Encoding::Xcdr2;
  Writer w(v2);
  if (!w.value(type, &value, 0)) {
    r.error = w.error();
    return r;
  }
  std::vector<std::byte>& b = w.bytes();
  const Extensibility ext = type.kind == Kind::Struct ? type.extensibility : Extensibility::Final;
  std::uint8_t id = 0x01;
  std::uint8_t options = 0;
  if (v2) {
    id = ext == Extensibility::Final ? 0x07 : ext == Extensibility::Appendable ? 0x09 : 0x0b;
    // XCDR2 bodies are padded to 4 bytes and the options say by how much, so a reader knows
    // where the data really ends.
    const std::size_t pad = (4 - (b.size() - 4) % 4) % 4;
    b.resize(b.size() + pad, std::byte{0});
    options = static_cast<std::uint8_t>(pad);
  } else if (ext == Extensibility::Mutable) {
    id = 0x03;
  }
  b[0] = std::byte{0};
  b[1] = std::byte{id};
  b[2] = std::byte{0};
  b[3] = std::byte{options};
  r.bytes = std::move(b);
  return r;
}

}  // namespace mitori::dyn
