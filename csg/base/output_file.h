// The one way csgrt writes a file ("nothing lost"): the bytes go to a hidden temporary file in
// the target's own folder, every write and the close are checked, the file is fsync'ed and
// renamed over the target, and the folder is fsync'ed. Any failure removes the temporary file
// and leaves an earlier output byte for byte as it was, then throws an OutputError that names
// the file and what failed (ENOSPC as "disk full").
//
// For whole contents at once:      WriteFileAtomically(path, bytes);
// For text written to a stream:    WriteFileAtomically(path, [&](std::ostream& f) { f << ...; });
// For a file produced piecewise, or by another program writing tempPath() by name: AtomicFile.
#pragma once

#include <cstddef>
#include <functional>
#include <iosfwd>
#include <stdexcept>
#include <string>
#include <string_view>

namespace csgrt {

class OutputError : public std::runtime_error {
 public:
  // what(): "PATH: ACTION: REASON" and the note (REASON from err, omitted when err is 0).
  OutputError(const std::string& path, const std::string& action, int err,
              const std::string& note = {});
  const std::string& path() const { return path_; }
  // The errno that caused it (ENOSPC, EFBIG, ...), 0 when there was none.
  int error() const { return error_; }

 private:
  std::string path_;
  int error_;
};

// errno in words: "disk full" (ENOSPC), "file too large (file-size limit)" (EFBIG), "disk quota
// exceeded" (EDQUOT), else strerror's text.
std::string DescribeOutputErrno(int err);

class AtomicFile {
 public:
  // Checks that path's folder exists and may be written and that path is not a folder, then
  // creates the temporary file (exclusively). Throws OutputError otherwise, before any work
  // whose result would have nowhere to go.
  explicit AtomicFile(std::string path);
  // Removes the temporary file unless Commit() succeeded.
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  const std::string& path() const { return path_; }
  const std::string& tempPath() const { return temp_; }
  // The temporary file exists (neither committed nor discarded).
  bool live() const { return live_; }

  // Appends all n bytes, or throws OutputError (the temporary file removed).
  void Write(const void* data, size_t n);
  void Write(std::string_view bytes) { Write(bytes.data(), bytes.size()); }
  // Syncs and closes the temporary file, renames it over the target and syncs the folder.
  // Throws OutputError on any failure; until the rename the target is untouched and the
  // temporary file is removed.
  void Commit();
  // Removes the temporary file now (nothing is written to the target).
  void Discard();
  // For a temporary file that another program wrote by its name (tempPath()): drops this
  // object's own descriptor, so that Commit() syncs what is in the file by reopening it.
  void ReleaseDescriptor();

 private:
  [[noreturn]] void Fail(const std::string& action, int err);

  std::string path_, temp_;
  int fd_ = -1;
  bool live_ = false;  // the temporary file exists and is ours
  int slot_ = -1;      // its entry in the signal handlers' list, -1 when not listed
};

// Writes bytes to path through an AtomicFile.
void WriteFileAtomically(const std::string& path, std::string_view bytes);
// Streams what emit writes into path through an AtomicFile (buffered; nothing reaches the
// target unless emit returns and every byte is written). An exception from emit, or a stream
// emit left failed, discards the file.
void WriteFileAtomically(const std::string& path, const std::function<void(std::ostream&)>& emit);

// The temporary file of a live AtomicFile, if any, for a signal handler that must remove it
// before exiting: async-signal-safe (fixed buffers, atomics, no allocation).
const char* LiveTempPath();
// Unlinks every live temporary file; async-signal-safe, for the same handlers.
void RemoveLiveTempFiles();

}  // namespace csgrt
