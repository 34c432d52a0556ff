#include "mitori/dyntype/idl.hpp"

#include <cctype>
#include <limits>
#include <map>
#include <optional>
#include <utility>
#include <variant>
#include <vector>

namespace mitori::dyn {

ParseError::ParseError(const std::string& message, std::size_t line, std::size_t column)
    : std::runtime_error(std::to_string(line) + ":" + std::to_string(column) + ": " + message),
      line_(line),
      column_(column) {}

namespace {

enum class Tok { Ident, Integer, Float, String, Char, Punct, End };

struct Token {
  Tok kind = Tok::End;
  std::string text;
  std::uint64_t integer = 0;
  std::size_t line = 1;
  std::size_t column = 1;
};

std::string describe(const Token& t) {
  switch (t.kind) {
    case Tok::End: return "end of input";
    case Tok::String: return "string literal";
    case Tok::Char: return "character literal";
    default: return "'" + t.text + "'";
  }
}

class Lexer {
 public:
  explicit Lexer(std::string_view text) : s_(text) {}

  std::vector<Token> run() {
    std::vector<Token> out;
    while (true) {
      skip_space_and_comments();
      Token t;
      t.line = line_;
      t.column = col_;
      if (i_ >= s_.size()) {
        out.push_back(t);
        return out;
      }
      const char c = s_[i_];
      if (std::isalpha(static_cast<unsigned char>(c)) || c == '_') {
        t.kind = Tok::Ident;
        while (i_ < s_.size() && (std::isalnum(static_cast<unsigned char>(s_[i_])) || s_[i_] == '_')) t.text += take();
      } else if (std::isdigit(static_cast<unsigned char>(c))) {
        number(t);
      } else if (c == '"' || c == '\'') {
        t.kind = c == '"' ? Tok::String : Tok::Char;
        take();
        while (i_ < s_.size() && s_[i_] != c) {
          if (s_[i_] == '\n') fail("unterminated literal");
          if (s_[i_] == '\\' && i_ + 1 < s_.size()) t.text += take();
          t.text += take();
        }
        if (i_ >= s_.size()) fail("unterminated literal");
        take();
      } else {
        t.kind = Tok::Punct;
        static constexpr std::string_view two[] = {"::", "<<", ">>"};
        bool matched = false;
        for (auto p : two) {
          if (s_.substr(i_, 2) == p) {
            t.text = std::string(p);
            take();
            take();
            matched = true;
            break;
          }
        }
        if (!matched) {
          if (std::string_view("{}()[]<>;,:=@+-*/%|&^~").find(c) == std::string_view::npos)
            fail(std::string("unexpected character '") + c + "'");
          t.text = std::string(1, take());
        }
      }
      out.push_back(std::move(t));
    }
  }

 private:
  [[noreturn]] void fail(const std::string& what) const { throw ParseError(what, line_, col_); }

  char take() {
    const char c = s_[i_++];
    if (c == '\n') {
      ++line_;
      col_ = 1;
    } else {
      ++col_;
    }
    return c;
  }

  void skip_space_and_comments() {
    bool line_start = col_ == 1;
    while (i_ < s_.size()) {
      const char c = s_[i_];
      if (c == '\n') {
        take();
        line_start = true;
      } else if (std::isspace(static_cast<unsigned char>(c))) {
        take();
      } else if (c == '#' && line_start) {
        // Preprocessor lines (#include, #pragma, include guards) carry no type information in
        // a self-contained text; continuation lines end in a backslash.
        while (i_ < s_.size() && s_[i_] != '\n') {
          if (s_[i_] == '\\' && i_ + 1 < s_.size() && s_[i_ + 1] == '\n') take();
          take();
        }
      } else if (s_.substr(i_, 2) == "//") {
        while (i_ < s_.size() && s_[i_] != '\n') take();
      } else if (s_.substr(i_, 2) == "/*") {
        const std::size_t l = line_, co = col_;
        take();
        take();
        while (i_ < s_.size() && s_.substr(i_, 2) != "*/") take();
        if (i_ >= s_.size()) throw ParseError("unterminated /* comment", l, co);
        take();
        take();
      } else {
        return;
      }
    }
  }

  void number(Token& t) {
    std::string digits;
    bool is_float = false;
    if (s_.substr(i_, 2) == "0x" || s_.substr(i_, 2) == "0X") {
      t.text += take();
      t.text += take();
      while (i_ < s_.size() && std::isxdigit(static_cast<unsigned char>(s_[i_]))) digits += take();
      t.text += digits;
      if (digits.empty()) fail("hexadecimal literal without digits");
      t.kind = Tok::Integer;
      t.integer = parse_digits(digits, 16);
      return;
    }
    while (i_ < s_.size()) {
      const char c = s_[i_];
      if (std::isdigit(static_cast<unsigned char>(c))) {
        digits += take();
      } else if (c == '.' || c == 'e' || c == 'E' ||
                 ((c == '+' || c == '-') && !digits.empty() && (digits.back() == 'e' || digits.back() == 'E'))) {
        is_float = true;
        digits += take();
      } else {
        break;
      }
    }
    // Suffixes of fixed-point and floating literals (d, D, f, F) carry no information for us.
    while (i_ < s_.size() && std::string_view("dDfFlL").find(s_[i_]) != std::string_view::npos) {
      is_float = is_float || s_[i_] == 'd' || s_[i_] == 'D';
      take();
    }
    t.text = digits;
    if (is_float) {
      t.kind = Tok::Float;
      return;
    }
    t.kind = Tok::Integer;
    const bool octal = digits.size() > 1 && digits[0] == '0';
    t.integer = parse_digits(octal ? digits.substr(1) : digits, octal ? 8 : 10);
  }

  std::uint64_t parse_digits(const std::string& digits, unsigned base) const {
    std::uint64_t v = 0;
    for (char c : digits) {
      const unsigned d = std::isdigit(static_cast<unsigned char>(c))
                             ? static_cast<unsigned>(c - '0')
                             : static_cast<unsigned>(std::tolower(static_cast<unsigned char>(c)) - 'a') + 10;
      if (d >= base) fail("invalid digit in integer literal");
      if (v > (std::numeric_limits<std::uint64_t>::max() - d) / base) fail("integer literal too large");
      v = v * base + d;
    }
    return v;
  }

  std::string_view s_;
  std::size_t i_ = 0;
  std::size_t line_ = 1;
  std::size_t col_ = 1;
};

struct Annotations {
  bool key = false;
  bool optional = false;
  std::optional<std::uint32_t> id;
  std::optional<std::int64_t> value;
  std::optional<Extensibility> extensibility;
  std::optional<std::uint32_t> bit_bound;
};

// A constant's value; only integers are usable as bounds, the rest are parsed and kept out.
using ConstValue = std::optional<std::int64_t>;
using Symbol = std::variant<TypeRef, ConstValue>;

class Parser {
 public:
  explicit Parser(std::vector<Token> tokens) : t_(std::move(tokens)) {}

  void parse_all() {
    while (!at_end()) definition();
  }

  TypeRef find_top(std::string_view name) const {
    std::string n(name);
    if (n.rfind("::", 0) == 0) n = n.substr(2);
    if (auto it = symbols_.find(n); it != symbols_.end()) {
      if (const auto* t = std::get_if<TypeRef>(&it->second);
          t && ((*t)->kind == Kind::Struct || (*t)->kind == Kind::Enum) && (*t)->name == n)
        return *t;
    }
    TypeRef found;
    int matches = 0;
    std::string known;
    for (const auto& [full, sym] : symbols_) {
      const auto* t = std::get_if<TypeRef>(&sym);
      if (!t || ((*t)->kind != Kind::Struct && (*t)->kind != Kind::Enum) || (*t)->name != full) continue;
      if (!known.empty()) known += ", ";
      known += full;
      if (n.find("::") == std::string::npos && full.size() > n.size() &&
          full.compare(full.size() - n.size(), n.size(), n) == 0 &&
          full.compare(full.size() - n.size() - 2, 2, "::") == 0) {
        found = *t;
        ++matches;
      }
    }
    if (matches == 1) return found;
    const Token& e = t_.back();
    throw ParseError(
        "type '" + std::string(name) + "' is not defined" +
            (known.empty() ? std::string(" (the text defines no struct or enum)") : " (defined: " + known + ")"),
        e.line, e.column);
  }

 private:
  const Token& peek(std::size_t ahead = 0) const { return t_[std::min(pos_ + ahead, t_.size() - 1)]; }
  bool at_end() const { return peek().kind == Tok::End; }
  const Token& next() {
    const Token& t = peek();
    if (pos_ < t_.size() - 1) ++pos_;
    return t;
  }
  bool is(std::string_view text, std::size_t ahead = 0) const {
    const Token& t = peek(ahead);
    return (t.kind == Tok::Punct || t.kind == Tok::Ident) && t.text == text;
  }
  bool accept(std::string_view text) {
    if (!is(text)) return false;
    next();
    return true;
  }
  [[noreturn]] void fail_at(const Token& t, const std::string& what) const { throw ParseError(what, t.line, t.column); }
  [[noreturn]] void expected(const std::string& what) const {
    fail_at(peek(), "expected " + what + ", got " + describe(peek()));
  }
  void expect(std::string_view text) {
    if (!accept(text)) expected("'" + std::string(text) + "'");
  }
  std::string identifier(const std::string& what) {
    if (peek().kind != Tok::Ident) expected(what);
    return next().text;
  }

  static bool unsupported_keyword(const std::string& w) {
    static const char* const words[] = {"union",     "map",       "bitset", "bitmask",  "wchar",
                                        "wstring",   "fixed",     "any",    "native",   "valuetype",
                                        "interface", "exception", "Object", "ValueBase"};
    for (const char* k : words) {
      if (w == k) return true;
    }
    return false;
  }
  [[noreturn]] void unsupported(const Token& t) const {
    fail_at(t, "'" + t.text +
                   "' is not supported by mitori's run-time types (no unions, maps, "
                   "bitsets, bitmasks, wide characters, fixed or long double)");
  }

  void definition() {
    Annotations ann = annotations();
    const Token& t = peek();
    if (accept("module")) {
      const std::string name = identifier("a module name");
      expect("{");
      scope_.push_back(name);
      while (!is("}")) {
        if (at_end()) expected("'}' closing module " + name);
        definition();
      }
      next();
      scope_.pop_back();
      expect(";");
    } else if (accept("struct")) {
      struct_def(ann);
    } else if (accept("enum")) {
      enum_def(ann);
    } else if (accept("typedef")) {
      typedef_def();
    } else if (accept("const")) {
      const_def();
    } else if (t.kind == Tok::Ident && unsupported_keyword(t.text)) {
      unsupported(t);
    } else if (accept(";")) {
      // A stray semicolon is harmless.
    } else {
      expected("a definition (module, struct, enum, typedef or const)");
    }
  }

  Annotations annotations() {
    Annotations a;
    while (is("@")) {
      next();
      const Token& at = peek();
      std::string name = identifier("an annotation name");
      while (accept("::")) name = identifier("an annotation name");
      std::vector<Token> args;
      if (accept("(")) {
        int depth = 1;
        while (depth > 0) {
          if (at_end()) expected("')' closing @" + name);
          if (is("(")) ++depth;
          if (is(")")) --depth;
          const Token& tok = next();
          if (depth > 0) args.push_back(tok);
        }
      }
      const auto flag = [&](bool& f) {
        f = args.empty() || (args.size() == 1 && args[0].text == "TRUE") ||
            (args.size() == 1 && args[0].text == "true");
      };
      const auto number = [&]() -> std::int64_t {
        Parser sub(args);
        sub.symbols_ = symbols_;
        sub.scope_ = scope_;
        sub.t_.push_back(Token{});
        if (args.empty()) fail_at(at, "@" + name + " needs a value");
        const std::int64_t v = sub.const_expr();
        if (!sub.at_end()) sub.expected("')'");
        return v;
      };
      if (name == "key") {
        flag(a.key);
      } else if (name == "optional") {
        flag(a.optional);
      } else if (name == "id") {
        const auto v = number();
        if (v < 0 || v > 0x0fffffff) fail_at(at, "@id out of range 0 .. 0x0fffffff");
        a.id = static_cast<std::uint32_t>(v);
      } else if (name == "value") {
        a.value = number();
      } else if (name == "bit_bound") {
        const auto v = number();
        if (v < 1 || v > 32) fail_at(at, "@bit_bound must be 1 .. 32 for an enum");
        a.bit_bound = static_cast<std::uint32_t>(v);
      } else if (name == "final") {
        a.extensibility = Extensibility::Final;
      } else if (name == "appendable") {
        a.extensibility = Extensibility::Appendable;
      } else if (name == "mutable") {
        a.extensibility = Extensibility::Mutable;
      } else if (name == "extensibility") {
        const std::string v = args.size() == 1 ? args[0].text : "";
        if (v == "FINAL")
          a.extensibility = Extensibility::Final;
        else if (v == "APPENDABLE")
          a.extensibility = Extensibility::Appendable;
        else if (v == "MUTABLE")
          a.extensibility = Extensibility::Mutable;
        else
          fail_at(at, "expected @extensibility(FINAL|APPENDABLE|MUTABLE)");
      }
      // Everything else (@topic, @nested, @default, @unit, @range, @verbatim, ...) does not
      // change the wire format.
    }
    return a;
  }

  std::string scoped(const std::string& local) const {
    std::string s;
    for (const auto& p : scope_) s += p + "::";
    return s + local;
  }

  void define(const Token& at, const std::string& local, Symbol sym) {
    const std::string full = scoped(local);
    if (symbols_.count(full) != 0) fail_at(at, "'" + full + "' is defined twice");
    symbols_.emplace(full, std::move(sym));
  }

  // Resolves a (possibly scoped) name from the innermost enclosing module outwards.
  const Symbol* lookup(const std::string& name, bool absolute) const {
    if (!absolute) {
      for (std::size_t n = scope_.size(); n > 0; --n) {
        std::string s;
        for (std::size_t i = 0; i < n; ++i) s += scope_[i] + "::";
        if (auto it = symbols_.find(s + name); it != symbols_.end()) return &it->second;
      }
    }
    if (auto it = symbols_.find(name); it != symbols_.end()) return &it->second;
    return nullptr;
  }

  std::pair<std::string, bool> scoped_name() {
    const bool absolute = accept("::");
    std::string name = identifier("a type name");
    while (is("::")) {
      next();
      name += "::" + identifier("a name after '::'");
    }
    return {name, absolute};
  }

  void struct_def(const Annotations& ann) {
    const Token& at = peek();
    const std::string local = identifier("a struct name");
    if (accept(";")) return;  // a forward declaration; the definition follows
    if (is(":")) fail_at(peek(), "struct inheritance is not supported");
    expect("{");
    std::vector<Member> members;
    std::uint32_t next_id = 0;
    while (!accept("}")) {
      if (at_end()) expected("'}' closing struct " + local);
      const Annotations mann = annotations();
      const Token& type_at = peek();
      TypeRef base = type_spec();
      bool first = true;
      do {
        const Token& name_at = peek();
        Member m;
        m.name = identifier("a member name");
        m.type = array_dims(base);
        m.key = mann.key;
        m.optional = mann.optional;
        m.id = first && mann.id ? *mann.id : next_id;
        next_id = m.id + 1;
        for (const auto& other : members) {
          if (other.name == m.name) fail_at(name_at, "member '" + m.name + "' is declared twice");
        }
        members.push_back(std::move(m));
        first = false;
      } while (accept(","));
      (void)type_at;
      expect(";");
    }
    expect(";");
    auto t = std::make_shared<Type>();
    t->kind = Kind::Struct;
    t->name = scoped(local);
    t->extensibility = ann.extensibility.value_or(Extensibility::Final);
    t->members = std::move(members);
    define(at, local, TypeRef(t));
  }

  void enum_def(const Annotations& ann) {
    const Token& at = peek();
    const std::string local = identifier("an enum name");
    expect("{");
    auto t = std::make_shared<Type>();
    t->kind = Kind::Enum;
    t->name = scoped(local);
    t->extensibility = ann.extensibility.value_or(Extensibility::Final);
    t->bit_bound = ann.bit_bound.value_or(32);
    std::int64_t next_value = 0;
    do {
      if (is("}")) break;  // a trailing comma
      const Annotations eann = annotations();
      const Token& name_at = peek();
      Enumerator e;
      e.name = identifier("an enumerator name");
      const std::int64_t v = eann.value.value_or(next_value);
      if (v < std::numeric_limits<std::int32_t>::min() || v > std::numeric_limits<std::int32_t>::max())
        fail_at(name_at, "enumerator value out of the int32 range");
      e.value = static_cast<std::int32_t>(v);
      next_value = v + 1;
      // Enumerators are constants in the enclosing scope in IDL, usable in @default and so on.
      define(name_at, e.name, ConstValue(v));
      t->enumerators.push_back(std::move(e));
    } while (accept(","));
    expect("}");
    expect(";");
    if (t->enumerators.empty()) fail_at(at, "enum " + local + " has no enumerators");
    define(at, local, TypeRef(t));
  }

  void typedef_def() {
    TypeRef base = type_spec();
    do {
      const Token& at = peek();
      const std::string local = identifier("a typedef name");
      define(at, local, array_dims(base));
    } while (accept(","));
    expect(";");
  }

  void const_def() {
    const Token& type_at = peek();
    bool integer = true;
    if (is("string") || is("float") || is("double") || is("boolean") || is("char") || is("wstring") || is("wchar")) {
      integer = false;
    }
    TypeRef type;
    if (!integer && !is("wstring") && !is("wchar")) {
      type = type_spec();
    } else if (!integer) {
      next();
    } else {
      type = type_spec();
      integer = type->kind != Kind::Enum && type->kind != Kind::Float32 && type->kind != Kind::Float64 &&
                type->kind != Kind::String && type->kind != Kind::Bool && type->kind != Kind::Char8;
      if (type->kind == Kind::Struct || type->kind == Kind::Sequence || type->kind == Kind::Array)
        fail_at(type_at, "a constant must have a primitive, string or enum type");
    }
    const Token& at = peek();
    const std::string local = identifier("a constant name");
    expect("=");
    ConstValue value;
    if (integer) {
      value = const_expr();
    } else {
      // Non-integer constants cannot size anything; skip their expression.
      while (!is(";")) {
        if (at_end()) expected("';'");
        next();
      }
    }
    expect(";");
    define(at, local, value);
  }

  // Integer constant expressions: | ^ & << >> + - * / % unary - + ~ and parentheses.
  std::int64_t const_expr() { return binary(0); }

  std::int64_t binary(int level) {
    static const std::vector<std::vector<std::string_view>> ops = {{"|"},        {"^"},      {"&"},
                                                                   {"<<", ">>"}, {"+", "-"}, {"*", "/", "%"}};
    if (level == static_cast<int>(ops.size())) return unary();
    std::int64_t lhs = binary(level + 1);
    while (true) {
      std::string_view op;
      for (auto o : ops[static_cast<std::size_t>(level)]) {
        if (peek().kind == Tok::Punct && peek().text == o) op = o;
      }
      // Inside `sequence<T, N>>` the '>>' closes two brackets; a shift there needs parentheses.
      if (op == ">>" && angle_depth_ > 0 && paren_depth_ == 0) op = {};
      if (op.empty()) return lhs;
      const Token& at = next();
      const std::int64_t rhs = binary(level + 1);
      lhs = apply(at, op, lhs, rhs);
    }
  }

  std::int64_t apply(const Token& at, std::string_view op, std::int64_t a, std::int64_t b) const {
    std::int64_t r = 0;
    const auto overflow = [&] { fail_at(at, "constant expression overflows 64 bits"); };
    if (op == "|") return a | b;
    if (op == "^") return a ^ b;
    if (op == "&") return a & b;
    if (op == "<<" || op == ">>") {
      if (b < 0 || b > 62) fail_at(at, "shift count out of range");
      if (op == ">>") return a >> b;
      if (__builtin_mul_overflow(a, std::int64_t{1} << b, &r)) overflow();
      return r;
    }
    if (op == "+" && __builtin_add_overflow(a, b, &r)) overflow();
    if (op == "-" && __builtin_sub_overflow(a, b, &r)) overflow();
    if (op == "*" && __builtin_mul_overflow(a, b, &r)) overflow();
    if (op == "/" || op == "%") {
      if (b == 0) fail_at(at, "division by zero in a constant expression");
      if (a == std::numeric_limits<std::int64_t>::min() && b == -1) overflow();
      r = op == "/" ? a / b : a % b;
    }
    return r;
  }

  std::int64_t unary() {
    const Token& t = peek();
    if (accept("-")) {
      const std::int64_t v = unary();
      if (v == std::numeric_limits<std::int64_t>::min()) fail_at(t, "constant out of range");
      return -v;
    }
    if (accept("+")) return unary();
    if (accept("~")) return ~unary();
    if (accept("(")) {
      ++paren_depth_;
      const std::int64_t v = const_expr();
      --paren_depth_;
      expect(")");
      return v;
    }
    if (t.kind == Tok::Integer) {
      next();
      if (t.integer > static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max()))
        fail_at(t, "integer literal too large");
      return static_cast<std::int64_t>(t.integer);
    }
    if (t.kind == Tok::Ident || is("::")) {
      const auto [name, absolute] = scoped_name();
      const Symbol* s = lookup(name, absolute);
      if (!s) fail_at(t, "unknown constant '" + name + "'");
      const auto* c = std::get_if<ConstValue>(s);
      if (!c) fail_at(t, "'" + name + "' is a type, not a constant");
      if (!*c) fail_at(t, "'" + name + "' is not an integer constant");
      return **c;
    }
    expected("an integer constant expression");
  }

  std::uint32_t positive_bound(const std::string& what) {
    const Token& at = peek();
    const std::int64_t v = const_expr();
    if (v <= 0 || v > std::numeric_limits<std::uint32_t>::max())
      fail_at(at, what + " must be 1 .. 4294967295, got " + std::to_string(v));
    return static_cast<std::uint32_t>(v);
  }

  TypeRef array_dims(TypeRef base) {
    std::vector<std::uint32_t> dims;
    while (accept("[")) {
      dims.push_back(positive_bound("an array dimension"));
      expect("]");
    }
    return dims.empty() ? base : array_of(std::move(base), std::move(dims));
  }

  TypeRef type_spec() {
    const Token& t = peek();
    if (t.kind != Tok::Ident && !is("::")) expected("a type");
    const std::string w = t.text;
    const auto simple = [&](Kind k) {
      next();
      return primitive(k);
    };
    if (w == "boolean") return simple(Kind::Bool);
    if (w == "octet") return simple(Kind::Octet);
    if (w == "char") return simple(Kind::Char8);
    if (w == "int8") return simple(Kind::Int8);
    if (w == "uint8") return simple(Kind::UInt8);
    if (w == "int16" || w == "short") return simple(Kind::Int16);
    if (w == "uint16") return simple(Kind::UInt16);
    if (w == "int32") return simple(Kind::Int32);
    if (w == "uint32") return simple(Kind::UInt32);
    if (w == "int64") return simple(Kind::Int64);
    if (w == "uint64") return simple(Kind::UInt64);
    if (w == "float") return simple(Kind::Float32);
    if (w == "double") return simple(Kind::Float64);
    if (w == "long") {
      next();
      if (is("double")) unsupported(Token{Tok::Ident, "long double", 0, t.line, t.column});
      if (accept("long")) return primitive(Kind::Int64);
      return primitive(Kind::Int32);
    }
    if (w == "unsigned") {
      next();
      if (accept("short")) return primitive(Kind::UInt16);
      if (accept("long")) return accept("long") ? primitive(Kind::UInt64) : primitive(Kind::UInt32);
      expected("'short' or 'long' after 'unsigned'");
    }
    if (w == "string") {
      next();
      if (accept("<")) {
        const AngleGuard g(*this);
        const std::uint32_t bound = positive_bound("a string bound");
        close_angle();
        return string_type(bound);
      }
      return string_type(0);
    }
    if (w == "sequence") {
      next();
      expect("<");
      const AngleGuard g(*this);
      TypeRef element = type_spec();
      std::uint32_t bound = 0;
      if (accept(",")) bound = positive_bound("a sequence bound");
      close_angle();
      return sequence_of(std::move(element), bound);
    }
    if (unsupported_keyword(w)) unsupported(t);
    if (w == "struct" || w == "enum") fail_at(t, "anonymous or inline " + w + " declarations are not supported");
    const auto [name, absolute] = scoped_name();
    const Symbol* s = lookup(name, absolute);
    if (!s) fail_at(t, "unknown type '" + name + "'");
    const auto* type = std::get_if<TypeRef>(s);
    if (!type) fail_at(t, "'" + name + "' is a constant, not a type");
    return *type;
  }

  // `sequence<sequence<T>>` lexes its end as one '>>' token.
  void close_angle() {
    if (accept(">")) return;
    if (is(">>")) {
      Token& t = t_[pos_];
      t.text = ">";
      ++t.column;
      return;
    }
    expected("'>'");
  }

  struct AngleGuard {
    explicit AngleGuard(Parser& p) : parser(p), saved_parens(p.paren_depth_) {
      ++parser.angle_depth_;
      parser.paren_depth_ = 0;
    }
    ~AngleGuard() {
      --parser.angle_depth_;
      parser.paren_depth_ = saved_parens;
    }
    AngleGuard(const AngleGuard&) = delete;
    AngleGuard& operator=(const AngleGuard&) = delete;
    Parser& parser;
    int saved_parens;
  };

  std::vector<Token> t_;
  std::size_t pos_ = 0;
  int angle_depth_ = 0;
  int paren_depth_ = 0;
  std::vector<std::string> scope_;
  std::map<std::string, Symbol> symbols_;
};

}  // namespace

TypeRef parse_omgidl(std::string_view text, std::string_view top_level_type_name) {
  Parser p(Lexer(text).run());
  p.parse_all();
  return p.find_top(top_level_type_name);
}

}  // namespace mitori::dyn
