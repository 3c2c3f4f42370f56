#include "render/readers/spans_protocol.h"

#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <system_error>

#include "csg/base/input_error.h"
#include "render/readers/lexer.h"
#include "render/readers/numbers.h"

namespace csgrt {

void AppendNumber(double d, std::string& out) {
  if (std::isinf(d)) {
    out += d > 0 ? "inf" : "-inf";
    return;
  }
  char buf[40];
  const auto r = std::to_chars(buf, buf + sizeof buf, d, std::chars_format::general, 17);
  out.append(buf, r.ptr);
}

void SpansProtocol::AnswerLine(std::string_view line, size_t lineNumber, std::string& out) {
  // Words on one line, numbered as the line is (render/readers/lexer.h).
  Lexer& lex = lexer_;
  lex.Reset(line, static_cast<int>(lineNumber));
  std::vector<Token>& tok = tokens_;
  lex.NextLine(tok);
  if (tok.empty() || tok[0].text[0] == '#') return;

  static const char* const kNames[6] = {"ox", "oy", "oz", "dx", "dy", "dz"};
  double v[6];
  for (size_t k = 0; k < 6; ++k) {
    if (k == tok.size())
      throw InputError(lex.Loc(static_cast<int>(lineNumber), static_cast<int>(line.size()) + 1),
                       "expected 6 numbers \"ox oy oz dx dy dz\", got " + std::to_string(k) +
                           " (missing " + kNames[k] + ")");
    v[k] = lex.Number(tok[k], kNames[k]);
  }
  if (tok.size() > 6)
    lex.Fail(tok[6], "expected the end of the line after 6 numbers, got " + Quote(tok[6].text));
  const Ray ray{Vec3(v[0], v[1], v[2]), Vec3(v[3], v[4], v[5])};
  if (ray.d.squaredNorm() == 0 || !std::isfinite(ray.d.squaredNorm()))
    lex.Fail(tok[3], "expected a non-zero direction of moderate size, got " + ToString(ray.d));

  tree_.Spans(ray, range_, spans_, scratch_);
  ++rays_;
  out += std::to_string(spans_.size());
  for (const Span& s : spans_) {
    out += ' ';
    AppendNumber(s.in.t, out);
    out += ' ';
    AppendNumber(s.out.t, out);
  }
  out += '\n';
}

std::string SpansProtocol::Answer(std::string_view text) {
  std::string out;
  size_t lineNumber = 0, start = 0;
  while (start < text.size()) {
    size_t end = text.find('\n', start);
    if (end == std::string_view::npos) end = text.size();
    AnswerLine(text.substr(start, end - start), ++lineNumber, out);
    start = end + 1;
  }
  return out;
}

namespace {

void WriteAll(int fd, std::string& buf) {
  size_t done = 0;
  while (done < buf.size()) {
    const ssize_t n = ::write(fd, buf.data() + done, buf.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw std::runtime_error(std::string("cannot write the answers: ") + std::strerror(errno));
    }
    done += static_cast<size_t>(n);
  }
  buf.clear();
}

}  // namespace

size_t SpansProtocol::Run(int inFd, int outFd) {
  constexpr size_t kChunk = size_t{1} << 16;
  std::string pending;  // the unfinished line carried over between reads
  std::string out;
  std::vector<char> buf(kChunk);
  size_t lineNumber = 0;
  const size_t raysBefore = rays_;
  auto answer = [&](std::string_view line) {
    try {
      AnswerLine(line, ++lineNumber, out);
    } catch (...) {
      WriteAll(outFd, out);  // the answers so far, then the error
      throw;
    }
  };
  while (true) {
    // Flush before a read that may block, so an interactive caller sees every answer.
    WriteAll(outFd, out);
    const ssize_t n = ::read(inFd, buf.data(), buf.size());
    if (n < 0) {
      if (errno == EINTR) continue;
      throw std::runtime_error(std::string("cannot read the rays: ") + std::strerror(errno));
    }
    if (n == 0) break;
    std::string_view chunk(buf.data(), static_cast<size_t>(n));
    while (!chunk.empty()) {
      const size_t nl = chunk.find('\n');
      if (nl == std::string_view::npos) {
        pending.append(chunk);
        if (pending.size() > kMaxLineBytes)
          throw InputError(inputName_, static_cast<int>(lineNumber + 1), 0,
                           "line is longer than " + std::to_string(kMaxLineBytes) + " bytes");
        break;
      }
      if (pending.empty()) {
        answer(chunk.substr(0, nl));
      } else {
        pending.append(chunk.substr(0, nl));
        answer(pending);
        pending.clear();
      }
      chunk.remove_prefix(nl + 1);
      if (out.size() >= kChunk) WriteAll(outFd, out);
    }
  }
  if (!pending.empty()) answer(pending);  // a last line without '\n'
  WriteAll(outFd, out);
  return rays_ - raysBefore;
}

}  // namespace csgrt
