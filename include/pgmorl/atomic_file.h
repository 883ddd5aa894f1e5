#pragma once
// Files that are either complete or absent under their final name. Every file of a run (stage
// files, policy files, manifest, checkpoint, timing, summary, the tools' reports) is written here:
// the contents go to `<path>.tmp` in the same folder, every write, the fsync and the close are
// checked, and only then is the temporary renamed over `path` (atomic on POSIX file systems). A full
// disk, an I/O error or a kill at any moment therefore leaves the previous file (or none) under
// `path`, never a truncated one. The temporary's name is fixed, so a writer killed mid-write leaves
// at most one stale `<path>.tmp`, which the next write of `path` replaces; two writers of the same
// path at once are not supported (a run's folder is held by its lock).
#include <ostream>
#include <sstream>
#include <string>

namespace pgmorl {

// Writes contents to a temporary file next to path, flushes and fsyncs it, checks every write and
// the close, then renames it over path. Throws std::runtime_error naming path and the OS error
// (e.g. "No space left on device"); on failure the temporary is removed and path is untouched.
void writeFileAtomic(const std::string& path, const std::string& contents);

// Appends by rewriting: current contents of path (if any) + text, through writeFileAtomic.
// A path that exists but cannot be read is an error (never replaced by text alone).
void appendFileAtomic(const std::string& path, const std::string& text);

// The temporary writeFileAtomic uses for path.
std::string atomicTempPath(const std::string& path);

// A file formatted with the usual stream operators (it is a std::ostringstream) and written whole by
// commit() through writeFileAtomic. Nothing is written when commit() is not called (e.g. an exception
// while formatting), so a half-formatted file never appears under path.
class AtomicFile : public std::ostringstream {
 public:
  explicit AtomicFile(std::string path) : path_(std::move(path)) {}
  const std::string& path() const { return path_; }
  // Throws std::runtime_error as writeFileAtomic does; also when a formatting error left the stream
  // in a failed state.
  void commit();

 private:
  std::string path_;
};

}  // namespace pgmorl
