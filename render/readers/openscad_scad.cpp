#include "render/readers/openscad_scad.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <vector>

#include "csg/base/input_error.h"

extern char** environ;

namespace csgrt {

namespace {

namespace fs = std::filesystem;

// A temporary file that is removed when this goes out of scope, however the scope is left.
class TempFile {
 public:
  explicit TempFile(const std::string& suffix) {
    const char* dir = std::getenv("TMPDIR");
    const std::string folder = dir && *dir ? dir : "/tmp";
    // Absolute: openscad resolves a relative output path against the model's folder.
    std::error_code ec;
    const fs::path absolute = fs::absolute(folder, ec);
    const std::string pattern = (ec ? folder : absolute.string()) + "/csgrt-XXXXXX" + suffix;
    std::vector<char> buf(pattern.begin(), pattern.end());
    buf.push_back('\0');
    const int fd = ::mkstemps(buf.data(), static_cast<int>(suffix.size()));
    if (fd < 0)
      throw std::runtime_error("cannot create a temporary file in " + folder + ": " +
                               std::strerror(errno));
    ::close(fd);
    path_ = buf.data();
  }
  ~TempFile() { ::unlink(path_.c_str()); }
  TempFile(const TempFile&) = delete;
  TempFile& operator=(const TempFile&) = delete;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

std::string ReadAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// One message openscad printed: "TAG: text" (ECHO, WARNING, DEPRECATED, ERROR, TRACE, ...) with
// the lines that continue it (an echoed string with a newline), or an untagged line (tag empty).
struct Message {
  std::string tag;
  std::string text;  // without "TAG: " and without the location
  std::string raw;   // the lines as openscad printed them
  SourceLoc where;   // the model's path with line 0 when openscad named no place
};

bool IsTag(const std::string& t) {
  if (t == "ECHO" || t == "TRACE" || t == "DEPRECATED") return true;
  // WARNING, ERROR and their kinds: FONT-WARNING, EXPORT-ERROR, UI-WARNING, PARSER-ERROR...
  auto endsWith = [&](const std::string& e) {
    return t.size() >= e.size() && t.compare(t.size() - e.size(), e.size(), e) == 0;
  };
  if (!endsWith("WARNING") && !endsWith("ERROR")) return false;
  for (char c : t)
    if (!(c >= 'A' && c <= 'Z') && c != '-') return false;
  return true;
}

// openscad names a place as "... in file NAME, line N" at the end of a message, NAME relative to
// the model's folder. Splits that off `text`; false when the text does not end so.
bool SplitLocation(std::string* text, std::string* file, int* line) {
  const size_t comma = text->rfind(", line ");
  if (comma == std::string::npos) return false;
  const std::string digits = text->substr(comma + 7);
  if (digits.empty() || digits.size() > 9 ||
      digits.find_first_not_of("0123456789") != std::string::npos)
    return false;
  const size_t in = text->rfind(" in file ", comma);
  if (in == std::string::npos) return false;
  *file = text->substr(in + 9, comma - in - 9);
  *line = std::stoi(digits);
  text->erase(in);
  return true;
}

// The place openscad named, as the user would write it: the model's own path as given (never
// the temporary .csg), another file (an include) by the model's folder as given joined with the
// name openscad printed.
std::string UserPath(const std::string& named, const std::string& model) {
  const fs::path n(named);
  fs::path p = n.is_absolute() ? n : (fs::path(model).parent_path() / n).lexically_normal();
  std::error_code ec;
  if (fs::equivalent(p, model, ec)) return model;
  // An include openscad found by its library path or the working folder is named from there.
  if (!fs::exists(p, ec) && fs::exists(n, ec)) p = n;
  return p.string();
}

std::vector<Message> ParseMessages(const std::string& log, const std::string& model) {
  std::vector<Message> out;
  bool open = false;  // the last message may still continue on the next line
  std::istringstream in(log);
  std::string line;
  while (std::getline(in, line)) {
    const size_t colon = line.find(": ");
    const std::string tag = colon == std::string::npos ? "" : line.substr(0, colon);
    if (IsTag(tag)) {
      out.push_back(Message{tag, line.substr(colon + 2), line, SourceLoc{model}});
    } else if (open) {
      out.back().text += "\n" + line;
      out.back().raw += "\n" + line;
    } else if (!line.empty()) {
      out.push_back(Message{"", line, line, SourceLoc{model}});
    }
    if (out.empty()) continue;
    Message& m = out.back();
    std::string file;
    int n = 0;
    // A located message is complete; an unlocated one (ECHO) may go on.
    if (!m.tag.empty() && SplitLocation(&m.text, &file, &n)) {
      m.where = SourceLoc{UserPath(file, model), n};
      open = false;
    } else {
      open = !m.tag.empty();
    }
  }
  return out;
}

bool IsWarning(const Message& m) {
  return m.tag == "DEPRECATED" ||
         (m.tag.size() >= 7 && m.tag.compare(m.tag.size() - 7, 7, "WARNING") == 0);
}
bool IsError(const Message& m) {
  return m.tag.size() >= 5 && m.tag.compare(m.tag.size() - 5, 5, "ERROR") == 0;
}

// "deprecated: ...", "font: ..." for the kinds of warning other than plain WARNING.
std::string WarningText(const Message& m) {
  if (m.tag == "WARNING") return m.text;
  if (m.tag == "DEPRECATED") return "deprecated: " + m.text;
  std::string kind = m.tag.substr(0, m.tag.size() - 7);  // FONT-WARNING -> font
  if (!kind.empty() && kind.back() == '-') kind.pop_back();
  for (char& c : kind) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return kind + ": " + m.text;
}

}  // namespace

OpenScadMessages ParseOpenScadMessages(const std::string& log, const std::string& model,
                                       const std::string& tempCsg) {
  OpenScadMessages out;
  // A line naming the temporary .csg says openscad could not write it ("Can't open file ... for
  // export", with status 0): the model is not read. Named without the temporary path, which
  // means nothing to the user.
  std::string rest;
  std::istringstream in(log);
  for (std::string line; std::getline(in, line);) {
    if (tempCsg.empty() || line.find(tempCsg) == std::string::npos) {
      rest += line + "\n";
      continue;
    }
    if (out.error) continue;
    for (size_t at; (at = line.find(tempCsg)) != std::string::npos;)
      line.replace(at, tempCsg.size(), "<temporary .csg>");
    const char* dir = std::getenv("TMPDIR");
    out.error = InputError(model, 0, 0,
                           "openscad could not write its .csg export to the temporary folder " +
                               fs::path(tempCsg).parent_path().string() +
                               (dir && *dir ? " (TMPDIR)" : "") + ": " + line);
  }
  const std::vector<Message> messages = ParseMessages(rest, model);
  for (size_t i = 0; i < messages.size(); ++i) {
    const Message& m = messages[i];
    if (m.tag == "ECHO" || m.tag.empty()) {
      out.echo += m.raw + "\n";
    } else if (IsWarning(m)) {
      Warning w{m.where, WarningText(m)};
      // openscad repeats a warning each time the code runs (up to five times in a row).
      bool seen = false;
      for (const Warning& o : out.warnings)
        seen = seen || (o.where == w.where && o.message == w.message);
      if (!seen) out.warnings.push_back(std::move(w));
    } else if (IsError(m) && !out.error) {
      // With the calls that led to it (openscad's TRACE lines after it), on one line.
      std::string text = m.text;
      for (size_t j = i + 1; j < messages.size() && messages[j].tag == "TRACE"; ++j)
        text += "; " + messages[j].text + " at " + messages[j].where.ToString();
      out.error = InputError(m.where, "openscad could not convert the model: " + text);
    }
  }
  return out;
}

std::string FindOpenScad() {
  const char* path = std::getenv("PATH");
  if (!path) return {};
  std::string dirs(path);
  size_t i = 0;
  while (i <= dirs.size()) {
    size_t colon = dirs.find(':', i);
    if (colon == std::string::npos) colon = dirs.size();
    std::string dir = dirs.substr(i, colon - i);
    if (dir.empty()) dir = ".";
    const std::string candidate = dir + "/openscad";
    struct stat st;
    if (::stat(candidate.c_str(), &st) == 0 && S_ISREG(st.st_mode) &&
        ::access(candidate.c_str(), X_OK) == 0)
      return candidate;
    i = colon + 1;
  }
  return {};
}

Scene LoadOpenScadScadFile(const std::string& path, OpenScadFacets facets,
                           const SceneLimits& limits, std::FILE* echo) {
  OpenScadOptions options;
  options.facets = facets;
  return LoadOpenScadScadFile(path, options, limits, echo);
}

Scene LoadOpenScadScadFile(const std::string& path, const OpenScadOptions& options,
                           const SceneLimits& limits, std::FILE* echo) {
  const std::string openscad = FindOpenScad();
  if (openscad.empty())
    throw InputError(path, 0, 0,
                     "reading .scad needs OpenSCAD, and 'openscad' is not on the PATH (install "
                     "it, or give a .csg exported by openscad -o model.csg)");
  {
    std::ifstream probe(path);
    if (!probe) throw InputError(path, 0, 0, std::string("cannot open: ") + std::strerror(errno));
  }
  TempFile csg(".csg");
  TempFile log(".log");

  // openscad -o TMP.csg MODEL.scad, its output and messages into the log.
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log.path().c_str(), O_WRONLY | O_TRUNC,
                                   0);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  std::vector<std::string> args = {openscad, "-o", csg.path(), path};
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  const int spawned = posix_spawn(&pid, openscad.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (spawned != 0)
    throw InputError(path, 0, 0, "cannot run " + openscad + ": " + std::strerror(spawned));
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  OpenScadMessages said = ParseOpenScadMessages(ReadAll(log.path()), path, csg.path());
  // What the model echoes is its author's output: shown as openscad shows it.
  if (echo) std::fputs(said.echo.c_str(), echo);
  // An ERROR ends openscad's evaluation (an assert, a recursion) and leaves an empty tree even
  // when it exits with status 0: the model failed, as its STL export does.
  if (!said.error && !(WIFEXITED(status) && WEXITSTATUS(status) == 0)) {
    // Then the first thing it said that is not the model's own output.
    std::istringstream lines(said.echo);
    std::string first;
    while (std::getline(lines, first) && (first.empty() || first.rfind("ECHO: ", 0) == 0)) {
    }
    said.error = InputError(
        path, 0, 0, "openscad could not convert the model" + (first.empty() ? "" : ": " + first));
  }
  if (said.error) {
    // The warnings before the error often say why (an unknown variable before a failed assert).
    if (echo)
      for (const Warning& w : said.warnings) std::fprintf(echo, "%s\n", w.ToString().c_str());
    throw *said.error;
  }
  const std::string text = ReadAll(csg.path());
  CheckLimit(text.size(), limits.maxFileBytes, "maxFileBytes", SourceLoc{path},
             "the converted .csg is too large");
  Scene scene = ReadOpenScadCsg(text, path + " (as .csg)", options, limits);
  scene.path = path;
  // openscad's warnings come first: they are about the model's text, which it read first.
  scene.warnings.insert(scene.warnings.begin(), said.warnings.begin(), said.warnings.end());
  return scene;
}

}  // namespace csgrt
