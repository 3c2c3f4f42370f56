#include "render/readers/openscad_scad.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <vector>

#include "csg/base/input_error.h"

extern char** environ;

namespace csgrt {

namespace {

// A temporary file that is removed when this goes out of scope, however the scope is left.
class TempFile {
 public:
  explicit TempFile(const std::string& suffix) {
    const char* dir = std::getenv("TMPDIR");
    std::string pattern = std::string(dir && *dir ? dir : "/tmp") + "/csgrt-XXXXXX" + suffix;
    std::vector<char> buf(pattern.begin(), pattern.end());
    buf.push_back('\0');
    const int fd = ::mkstemps(buf.data(), static_cast<int>(suffix.size()));
    if (fd < 0)
      throw std::runtime_error("cannot create a temporary file in " + pattern + ": " +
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

// The first line of openscad's messages that says what went wrong.
std::string FirstError(const std::string& log) {
  std::istringstream in(log);
  std::string line, fallback;
  while (std::getline(in, line)) {
    if (line.rfind("ERROR", 0) == 0) return line;
    if (fallback.empty() && !line.empty()) fallback = line;
  }
  return fallback;
}

}  // namespace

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
                           const SceneLimits& limits) {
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
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    const std::string why = FirstError(ReadAll(log.path()));
    throw InputError(path, 0, 0,
                     "openscad could not convert the model" + (why.empty() ? "" : ": " + why));
  }
  const std::string text = ReadAll(csg.path());
  CheckLimit(text.size(), limits.maxFileBytes, "maxFileBytes", SourceLoc{path},
             "the converted .csg is too large");
  Scene scene = ReadOpenScadCsg(text, path + " (as .csg)", facets, limits);
  scene.path = path;
  return scene;
}

}  // namespace csgrt
