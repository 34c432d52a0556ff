#include "mitori/dyntype/idl.hpp"

#include <map>
#include <set>
#include <stdexcept>
#include <utility>
#include <vector>

namespace mitori::dyn {
namespace {

std::vector<std::string> split_scope(const std::string& name) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  while (true) {
    const auto pos = name.find("::", start);
    if (pos == std::string::npos) {
      parts.push_back(name.substr(start));
      return parts;
    }
    parts.push_back(name.substr(start, pos - start));
    start = pos + 2;
  }
}

struct Decl {
  std::vector<std::string> scope;  // the modules it is declared in
  std::string text;                // without indentation, one line per entry
};

class Writer {
 public:
  void emit_named(const Type& t, int depth) {
    check_depth(depth);
    if (t.name.empty()) {
      throw std::invalid_argument("to_omgidl: a " + std::string(kind_name(t.kind)) + " type has no name");
    }
    if (auto it = defined_.find(t.name); it != defined_.end()) {
      if (it->second != &t && !equal(*it->second, t)) {
        throw std::invalid_argument("to_omgidl: two different types are named " + t.name);
      }
      return;
    }
    if (in_progress_.count(t.name) != 0) {
      throw std::invalid_argument("to_omgidl: " + t.name + " contains itself");
    }
    in_progress_.insert(t.name);
    auto scope = split_scope(t.name);
    const std::string local = scope.back();
    scope.pop_back();
    std::string text;
    if (t.kind == Kind::Enum) {
      text = enum_text(t, local);
    } else {
      text = struct_text(t, local, scope, depth);
    }
    decls_.push_back({std::move(scope), std::move(text)});
    in_progress_.erase(t.name);
    defined_.emplace(t.name, &t);
  }

  std::string finish() const {
    std::string out;
    std::vector<std::string> open;
    for (const auto& d : decls_) {
      std::size_t common = 0;
      while (common < open.size() && common < d.scope.size() && open[common] == d.scope[common]) ++common;
      while (open.size() > common) {
        open.pop_back();
        out += std::string(2 * open.size(), ' ') + "};\n";
      }
      while (open.size() < d.scope.size()) {
        out += std::string(2 * open.size(), ' ') + "module " + d.scope[open.size()] + " {\n";
        open.push_back(d.scope[open.size()]);
      }
      const std::string indent(2 * open.size(), ' ');
      std::size_t start = 0;
      while (start < d.text.size()) {
        const auto nl = d.text.find('\n', start);
        out += indent + d.text.substr(start, nl - start) + "\n";
        start = nl + 1;
      }
    }
    while (!open.empty()) {
      open.pop_back();
      out += std::string(2 * open.size(), ' ') + "};\n";
    }
    return out;
  }

 private:
  static void check_depth(int depth) {
    if (depth > kMaxTypeDepth) throw std::invalid_argument("to_omgidl: type nested too deeply");
  }

  static std::string enum_text(const Type& t, const std::string& local) {
    std::string s;
    if (t.extensibility == Extensibility::Appendable) s += "@appendable\n";
    if (t.extensibility == Extensibility::Mutable) s += "@mutable\n";
    if (t.bit_bound != 32) s += "@bit_bound(" + std::to_string(t.bit_bound) + ")\n";
    s += "enum " + local + " {\n";
    std::int64_t next = 0;
    for (std::size_t i = 0; i < t.enumerators.size(); ++i) {
      const auto& e = t.enumerators[i];
      s += "  ";
      if (e.value != next) s += "@value(" + std::to_string(e.value) + ") ";
      s += e.name + (i + 1 < t.enumerators.size() ? ",\n" : "\n");
      next = static_cast<std::int64_t>(e.value) + 1;
    }
    s += "};\n";
    return s;
  }

  std::string struct_text(const Type& t, const std::string& local, const std::vector<std::string>& scope, int depth) {
    std::string body;
    for (const auto& m : t.members) {
      if (!m.type) throw std::invalid_argument("to_omgidl: " + t.name + "." + m.name + " has no type");
      std::string line = "  ";
      if (m.key) line += "@key ";
      if (m.optional) line += "@optional ";
      if (t.extensibility == Extensibility::Mutable) line += "@id(" + std::to_string(m.id) + ") ";
      const Type& mt = *m.type;
      if (mt.kind == Kind::Array) {
        line += type_expr(*mt.element, t.name + "_" + m.name, scope, depth + 1) + " " + m.name + dims_text(mt);
      } else {
        line += type_expr(mt, t.name + "_" + m.name, scope, depth + 1) + " " + m.name;
      }
      body += line + ";\n";
    }
    const char* ext = t.extensibility == Extensibility::Final        ? "@final"
                      : t.extensibility == Extensibility::Appendable ? "@appendable"
                                                                     : "@mutable";
    return std::string(ext) + "\nstruct " + local + " {\n" + body + "};\n";
  }

  static std::string dims_text(const Type& array) {
    std::string s;
    for (auto d : array.dims) s += "[" + std::to_string(d) + "]";
    return s;
  }

  // The IDL spelling of a type used as a member or element. Named types are emitted first;
  // arrays cannot appear inline as an element, so they get a typedef in the user's module.
  std::string type_expr(const Type& t, const std::string& hint, const std::vector<std::string>& scope, int depth) {
    check_depth(depth);
    switch (t.kind) {
      case Kind::String: return t.bound ? "string<" + std::to_string(t.bound) + ">" : "string";
      case Kind::Enum:
      case Kind::Struct: emit_named(t, depth); return t.name;
      case Kind::Sequence: {
        if (!t.element) throw std::invalid_argument("to_omgidl: a sequence has no element type");
        std::string s = "sequence<" + type_expr(*t.element, hint, scope, depth + 1);
        if (t.bound) s += ", " + std::to_string(t.bound);
        return s + ">";
      }
      case Kind::Array: {
        if (!t.element) throw std::invalid_argument("to_omgidl: an array has no element type");
        const std::string elem = type_expr(*t.element, hint, scope, depth + 1);
        std::string local = sanitize(hint) + "_array";
        std::string full;
        for (int n = 1;; ++n) {
          const std::string candidate = n == 1 ? local : local + std::to_string(n);
          full = join(scope, candidate);
          if (typedefs_.count(full) == 0 && defined_.count(full) == 0) {
            local = candidate;
            break;
          }
        }
        typedefs_.insert(full);
        decls_.push_back({scope, "typedef " + elem + " " + local + dims_text(t) + ";\n"});
        return full;
      }
      default: return std::string(kind_name(t.kind));
    }
  }

  static std::string sanitize(const std::string& scoped) {
    const auto parts = split_scope(scoped);
    return parts.back();
  }

  static std::string join(const std::vector<std::string>& scope, const std::string& local) {
    std::string s;
    for (const auto& p : scope) s += p + "::";
    return s + local;
  }

  std::map<std::string, const Type*> defined_;
  std::set<std::string> in_progress_;
  std::set<std::string> typedefs_;
  std::vector<Decl> decls_;
};

}  // namespace

std::string to_omgidl(const Type& top) {
  if (top.kind != Kind::Struct && top.kind != Kind::Enum) {
    throw std::invalid_argument("to_omgidl: the top-level type must be a struct or an enum, not " +
                                std::string(kind_name(top.kind)));
  }
  Writer w;
  w.emit_named(top, 0);
  return w.finish();
}

}  // namespace mitori::dyn
