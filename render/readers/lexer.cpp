#include "render/readers/lexer.h"

#include <charconv>

#include "csg/base/input_error.h"
#include "render/readers/numbers.h"

namespace csgrt {

namespace {
bool IsDigit(char c) { return c >= '0' && c <= '9'; }
bool IsAlpha(char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z'); }
}  // namespace

Lexer::Lexer(std::string_view text, std::string file, LexerOptions options, int firstLine)
    : text_(text), file_(std::move(file)), options_(options), line_(firstLine) {
  for (char c : {' ', '\t', '\r', '\v', '\f', '\n'})
    class_[static_cast<unsigned char>(c)] |= kBlank;
  for (char c : options_.punctuation) class_[static_cast<unsigned char>(c)] |= kPunct;
  if (options_.lineComment)
    class_[static_cast<unsigned char>(options_.lineComment)] |= kLineComment;
  if (options_.cComments) class_[static_cast<unsigned char>('/')] |= kSlash;
}

void Lexer::Advance(size_t n) {
  for (const size_t end = i_ + n; i_ < end; ++i_)
    if (text_[i_] == '\n') {
      ++line_;
      lineStart_ = i_ + 1;
    }
}

void Lexer::SkipBlank(bool stopAtNewline) {
  while (i_ < text_.size()) {
    const char c = text_[i_];
    if (!Class(c)) return;  // the common case: a token starts here
    if (c == '\n') {
      if (stopAtNewline) return;
      Advance(1);
    } else if (IsBlank(c)) {
      ++i_;
    } else if (options_.lineComment && c == options_.lineComment) {
      while (i_ < text_.size() && text_[i_] != '\n') ++i_;
    } else if (options_.cComments && c == '/' && text_.compare(i_, 2, "//") == 0) {
      while (i_ < text_.size() && text_[i_] != '\n') ++i_;
    } else if (options_.cComments && c == '/' && text_.compare(i_, 2, "/*") == 0) {
      const size_t end = text_.find("*/", i_ + 2);
      if (end == std::string_view::npos)
        throw InputError(Loc(line_, Column(i_)), "unterminated comment");
      Advance(end + 2 - i_);
    } else {
      return;
    }
  }
}

bool Lexer::AtEnd() {
  SkipBlank(false);
  return i_ >= text_.size();
}

Token Lexer::Next() {
  SkipBlank(false);
  return Scan();
}

Token Lexer::Scan() {
  Token tok;
  tok.line = line_;
  tok.column = Column(i_);
  if (i_ >= text_.size()) return tok;
  const char c = text_[i_];
  if (options_.cTokens) {
    LexCToken(tok);
    return tok;
  }
  size_t j = i_ + 1;
  if (IsPunct(c)) {
    tok.kind = TokenKind::kPunct;
  } else {
    tok.kind = TokenKind::kWord;
    // A word ends at a blank, punctuation or the line-comment character ('/' may stand in a
    // word: it starts a comment only at a token's start).
    while (j < text_.size() && !(Class(text_[j]) & (kBlank | kPunct | kLineComment))) ++j;
  }
  tok.text = text_.substr(i_, j - i_);
  i_ = j;
  return tok;
}

void Lexer::LexCToken(Token& tok) {
  const char c = text_[i_];
  size_t j = i_ + 1;
  if (IsAlpha(c) || c == '_' || c == '$') {
    while (j < text_.size() && (IsAlpha(text_[j]) || IsDigit(text_[j]) || text_[j] == '_')) ++j;
    tok.kind = TokenKind::kIdent;
  } else if (IsDigit(c) || (c == '.' && i_ + 1 < text_.size() && IsDigit(text_[i_ + 1]))) {
    while (j < text_.size() && (IsDigit(text_[j]) || text_[j] == '.')) ++j;
    if (j < text_.size() && (text_[j] == 'e' || text_[j] == 'E')) {
      size_t k = j + 1;
      if (k < text_.size() && (text_[k] == '+' || text_[k] == '-')) ++k;
      if (k < text_.size() && IsDigit(text_[k])) {
        while (k < text_.size() && IsDigit(text_[k])) ++k;
        j = k;
      }
    }
    tok.kind = TokenKind::kNumber;
  } else if (c == '"') {
    for (;;) {
      if (j >= text_.size() || text_[j] == '\n') Fail(tok, "unterminated string");
      if (text_[j] == '"') break;
      j += text_[j] == '\\' && j + 1 < text_.size() ? 2 : 1;
    }
    ++j;
    tok.kind = TokenKind::kString;
  } else if (IsPunct(c)) {
    tok.kind = TokenKind::kPunct;
  } else {
    Fail(tok, std::string("unexpected character '") + c + "'");
  }
  tok.text = text_.substr(i_, j - i_);
  i_ = j;
}

bool Lexer::NextLine(std::vector<Token>& out) {
  out.clear();
  if (i_ >= text_.size()) return false;
  lastLine_ = line_;
  for (;;) {
    if (i_ < text_.size() && Class(text_[i_])) SkipBlank(true);
    if (i_ >= text_.size()) break;
    if (text_[i_] == '\n') {
      Advance(1);
      break;
    }
    out.push_back(Scan());
  }
  return true;
}

std::string Lexer::StringValue(const Token& t) {
  std::string s;
  const std::string_view body = t.text.substr(1, t.text.size() - 2);  // without the quotes
  for (size_t j = 0; j < body.size(); ++j) {
    if (body[j] == '\\' && j + 1 < body.size()) {
      const char e = body[++j];
      s += e == 'n' ? '\n' : e == 't' ? '\t' : e;
    } else {
      s += body[j];
    }
  }
  return s;
}

void Lexer::SkipLine() {
  while (i_ < text_.size() && text_[i_] != '\n') ++i_;
}

void Lexer::Fail(const Token& t, const std::string& message) const {
  throw InputError(Loc(t), message);
}

// The location (a copy of the file name) is made only when the number is refused: a mesh file
// has millions of numbers.
double Lexer::Number(const Token& t, std::string_view what) const {
  double v;
  if (ScanNumber(t.text, &v) == NumberStatus::kOk) return v;
  return ParseNumber(t.text, Loc(t), what);
}

uint64_t Lexer::Count(const Token& t, std::string_view what, uint64_t max) const {
  uint64_t v = 0;
  const auto r = std::from_chars(t.text.data(), t.text.data() + t.text.size(), v);
  if (!t.text.empty() && r.ec == std::errc() && r.ptr == t.text.data() + t.text.size() && v <= max)
    return v;
  return ParseCount(t.text, Loc(t), what, max);
}

}  // namespace csgrt
