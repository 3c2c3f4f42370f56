#include "render/readers/lexer.h"

#include "csg/base/input_error.h"
#include "render/readers/numbers.h"

namespace csgrt {

namespace {
bool IsDigit(char c) { return c >= '0' && c <= '9'; }
bool IsAlpha(char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z'); }
}  // namespace

Lexer::Lexer(std::string_view text, std::string file, LexerOptions options, int firstLine)
    : text_(text), file_(std::move(file)), options_(options), line_(firstLine) {}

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
    while (j < text_.size() && !IsBlank(text_[j]) && !IsPunct(text_[j]) &&
           !(options_.lineComment && text_[j] == options_.lineComment))
      ++j;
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
      if (text_[j] == '\\' && j + 1 < text_.size()) {
        const char e = text_[j + 1];
        tok.str += e == 'n' ? '\n' : e == 't' ? '\t' : e;
        j += 2;
      } else {
        tok.str += text_[j++];
      }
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
    SkipBlank(true);
    if (i_ >= text_.size()) break;
    if (text_[i_] == '\n') {
      Advance(1);
      break;
    }
    out.push_back(Next());
  }
  return true;
}

void Lexer::SkipLine() {
  while (i_ < text_.size() && text_[i_] != '\n') ++i_;
}

void Lexer::Fail(const Token& t, const std::string& message) const {
  throw InputError(Loc(t), message);
}

double Lexer::Number(const Token& t, std::string_view what) const {
  return ParseNumber(t.text, Loc(t), what);
}

uint64_t Lexer::Count(const Token& t, std::string_view what, uint64_t max) const {
  return ParseCount(t.text, Loc(t), what, max);
}

}  // namespace csgrt
