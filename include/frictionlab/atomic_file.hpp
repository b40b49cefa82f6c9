// Output files: written whole (to a temporary name beside the target, then
// renamed) or not at all. A symbolic link is written through (its target is
// replaced, the link stays); a target that is not a regular file (a FIFO, a
// device, /dev/stdout) is streamed to directly, never renamed over. SIGINT,
// SIGTERM and SIGHUP remove the temporaries before the process dies.
#pragma once

#include <fstream>
#include <string>
#include <vector>

namespace frictionlab {

// Opens a temporary file at construction, so an unwritable path fails before any
// work is done; commit() renames it onto the target; otherwise the destructor
// removes it.
class AtomicFile {
 public:
  AtomicFile(std::string path, std::string what);  // what: e.g. "--out"
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;
  ~AtomicFile();
  std::ostream& stream() { return stream_; }
  // For a file another program writes: close our stream, let it write here.
  const std::string& temporary_path() {
    stream_.close();
    return temporary_;
  }
  void commit();
  const std::string& path() const { return path_; }
  // The file written in the end (a link's target), for telling two outputs apart.
  const std::string& destination() const { return destination_; }

 private:
  friend void commit_all(const std::vector<AtomicFile*>& files);
  // Flushes and checks the stream; throws as commit() would.
  void finish_writing();
  void fail(const std::string& reason);

  std::string path_, destination_, temporary_, what_;
  std::ofstream stream_;
  bool streaming_ = false;  // writing the target itself (not a regular file)
  int slot_ = -1;           // where the signal handler finds the temporary
  bool committed_ = false;
};

// Commits several outputs together: every stream is flushed and checked before
// the first rename, so one failing output leaves none of them. Refuses two
// outputs that end in the same file.
void commit_all(const std::vector<AtomicFile*>& files);
// Throws InputError when two of the outputs end in the same file.
void require_distinct(const std::vector<const AtomicFile*>& files);

}  // namespace frictionlab
