#include "xml_check.hpp"

#include <cstdio>
#include <cstring>
#include <vector>

namespace eacik {
namespace detail {
namespace {

struct Position {
  std::size_t line = 1;
  std::size_t column = 1;
};

std::string at(const Position& p) {
  return "line " + std::to_string(p.line) + ", column " + std::to_string(p.column);
}

bool is_space(char c) {
  return c == ' ' || c == '\t' || c == '\n' || c == '\r';
}

bool is_name_start(char c) {
  const unsigned char u = static_cast<unsigned char>(c);
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_' || c == ':' || u >= 0x80;
}

bool is_name_char(char c) {
  return is_name_start(c) || (c >= '0' && c <= '9') || c == '-' || c == '.';
}

// A byte-by-byte reader that keeps the line and column of its position.
class Reader {
 public:
  explicit Reader(const std::string& text) : s_(text) {}
  bool end() const { return i_ >= s_.size(); }
  char peek(std::size_t k = 0) const { return i_ + k < s_.size() ? s_[i_ + k] : '\0'; }
  bool starts_with(const char* t) const { return s_.compare(i_, std::strlen(t), t) == 0; }
  Position position() const { return pos_; }
  std::size_t index() const { return i_; }
  std::size_t size() const { return s_.size(); }
  // Moves one byte on: a line feed, a carriage return not followed by one, or CR LF ends a
  // line; UTF-8 continuation bytes add no column.
  void next() {
    const unsigned char c = static_cast<unsigned char>(s_[i_++]);
    if (c == '\n' || (c == '\r' && peek() != '\n')) {
      ++pos_.line;
      pos_.column = 1;
    } else if (c != '\r' && (c & 0xC0) != 0x80) {
      ++pos_.column;
    }
  }
  void skip(std::size_t n) {
    while (n-- > 0 && !end()) next();
  }
  void skip_bytes_uncounted(std::size_t n) { i_ += n; }
  void skip_spaces() {
    while (!end() && is_space(peek())) next();
  }
  // Moves past `terminator`; false (at the end) when it does not come.
  bool skip_past(const char* terminator) {
    while (!end()) {
      if (starts_with(terminator)) {
        skip(std::strlen(terminator));
        return true;
      }
      next();
    }
    return false;
  }
  std::string name() {
    std::string n;
    if (end() || !is_name_start(peek())) return n;
    while (!end() && is_name_char(peek())) {
      n.push_back(peek());
      next();
    }
    return n;
  }
  // A short, printable excerpt of the text from here, for messages.
  std::string excerpt() const {
    std::string out;
    for (std::size_t k = i_; k < s_.size() && k < i_ + 24; ++k) {
      const unsigned char c = static_cast<unsigned char>(s_[k]);
      if (c == '\n' || c == '\r') break;
      if (c >= 0x20 && c < 0x7f) {
        out.push_back(static_cast<char>(c));
      } else {
        char hex[8];
        std::snprintf(hex, sizeof hex, "\\x%02x", c);
        out += hex;
      }
    }
    return "\"" + out + (i_ + 24 < s_.size() ? "...\"" : "\"");
  }

 private:
  const std::string& s_;
  std::size_t i_ = 0;
  Position pos_;
};

struct Open {
  std::string name;
  Position at;
};

}  // namespace

std::string xml_problem(const std::string& xml) {
  if (xml.size() >= 2 &&
      ((xml[0] == '\xff' && xml[1] == '\xfe') || (xml[0] == '\xfe' && xml[1] == '\xff'))) {
    return "the document is UTF-16 (it starts with a UTF-16 byte order mark): save it as UTF-8";
  }
  Reader r(xml);
  if (r.starts_with("\xef\xbb\xbf")) r.skip_bytes_uncounted(3);  // UTF-8 byte order mark
  const auto early = [&](const std::string& inside, const Position& opened) {
    return "the document ends early (truncated?) at " + at(r.position()) + ", inside " + inside +
           " opened at " + at(opened);
  };
  std::vector<Open> open;
  bool root_closed = false;
  while (!r.end()) {
    const Position start = r.position();
    if (r.peek() != '<') {
      if (!open.empty() || root_closed) {
        r.next();  // text content, or text after the root element (ignored, as by TinyXML)
      } else if (is_space(r.peek())) {
        r.next();
      } else {
        return at(start) + ": text before the root element, where '<' is expected: " + r.excerpt() +
               " (is this an XML file?)";
      }
      continue;
    }
    if (r.starts_with("<!--")) {
      r.skip(4);
      if (!r.skip_past("-->")) return early("a comment", start);
    } else if (r.starts_with("<![CDATA[")) {
      r.skip(9);
      if (!r.skip_past("]]>")) return early("a CDATA section", start);
    } else if (r.starts_with("<?")) {
      r.skip(2);
      if (!r.skip_past("?>")) return early("a processing instruction <?...?>", start);
    } else if (r.starts_with("<!")) {
      // A declaration such as <!DOCTYPE ...>, with an internal subset in [...] and quoted text.
      r.skip(2);
      int depth = 0;
      char quote = 0;
      bool closed = false;
      while (!r.end() && !closed) {
        const char c = r.peek();
        if (quote != 0) {
          if (c == quote) quote = 0;
        } else if (c == '"' || c == '\'') {
          quote = c;
        } else if (c == '[') {
          ++depth;
        } else if (c == ']') {
          --depth;
        } else if (c == '>' && depth <= 0) {
          closed = true;
        }
        r.next();
      }
      if (!closed) return early("a declaration <!...>", start);
    } else if (r.peek(1) == '/') {
      r.skip(2);
      const Position name_at = r.position();
      const std::string name = r.name();
      if (name.empty()) {
        if (r.end()) return early("an end tag", start);
        return at(name_at) + ": '</' is followed by " + r.excerpt() +
               ", where an element name is expected";
      }
      r.skip_spaces();
      if (r.end()) return early("the end tag </" + name, start);
      if (r.peek() != '>') {
        return at(r.position()) + ": the end tag </" + name + " goes on with " + r.excerpt() +
               ", where '>' is expected";
      }
      r.next();
      if (open.empty()) {
        return at(start) + ": the end tag </" + name + "> closes no open element";
      }
      if (open.back().name != name) {
        return at(start) + ": the end tag </" + name + "> does not match <" + open.back().name +
               "> opened at " + at(open.back().at);
      }
      open.pop_back();
      if (open.empty()) root_closed = true;
    } else {
      r.next();
      const std::string name = r.name();
      if (name.empty()) {
        if (r.end()) return early("markup", start);
        return at(start) + ": '<' is followed by " + r.excerpt() +
               ", where an element name is expected";
      }
      std::vector<std::string> attributes;
      for (bool done = false; !done;) {
        r.skip_spaces();
        if (r.end() || (r.peek() == '/' && r.index() + 1 == r.size())) {
          return early("the start tag <" + name, start);
        }
        if (r.peek() == '>') {
          r.next();
          open.push_back(Open{name, start});
          done = true;
          continue;
        }
        if (r.starts_with("/>")) {
          r.skip(2);
          if (open.empty()) root_closed = true;
          done = true;
          continue;
        }
        const Position attribute_at = r.position();
        const std::string attribute = r.name();
        if (attribute.empty()) {
          return at(attribute_at) + ": the start tag <" + name + " goes on with " + r.excerpt() +
                 ", where an attribute name, '>' or '/>' is expected";
        }
        for (const std::string& seen : attributes) {
          if (seen == attribute) {
            return at(attribute_at) + ": <" + name + "> has the attribute '" + attribute +
                   "' twice";
          }
        }
        attributes.push_back(attribute);
        r.skip_spaces();
        if (r.end()) return early("the start tag <" + name, start);
        if (r.peek() != '=') {
          return at(r.position()) + ": the attribute '" + attribute + "' of <" + name +
                 "> goes on with " + r.excerpt() + ", where '=' and a value are expected";
        }
        r.next();
        r.skip_spaces();
        if (r.end()) return early("the start tag <" + name, start);
        const char quote = r.peek();
        if (quote == '"' || quote == '\'') {
          const Position value_at = r.position();
          r.next();
          while (!r.end() && r.peek() != quote) r.next();
          if (r.end()) {
            return early("the value of the attribute '" + attribute + "' of <" + name + ">",
                         value_at);
          }
          r.next();
        } else {
          // An unquoted value, which TinyXML reads up to a space or the end of the tag.
          while (!r.end() && !is_space(r.peek()) && r.peek() != '>' && !r.starts_with("/>")) {
            r.next();
          }
        }
      }
    }
  }
  if (!open.empty()) {
    std::string where = early("<" + open.back().name + ">", open.back().at);
    if (open.size() > 1) {
      where += " (" + std::to_string(open.size()) + " elements open, the outermost <" +
               open.front().name + "> at " + at(open.front().at) + ")";
    }
    return where;
  }
  if (!root_closed) {
    if (xml.find_first_not_of(" \t\r\n") == std::string::npos) {
      return std::string("the document is ") + (xml.empty() ? "empty" : "whitespace only") +
             ": a URDF document is a <robot> element";
    }
    return "the document ends early (truncated?) at " + at(r.position()) +
           ", before any element: it holds only declarations or comments, and a URDF document "
           "is a <robot> element";
  }
  return "";
}

}  // namespace detail
}  // namespace eacik
