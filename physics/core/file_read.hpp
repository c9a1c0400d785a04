// Reading an input file whole, safely: the one way every reader of telenano
// takes its bytes (height maps, parameter files, sidecars, recordings,
// operator traces, target lists).
//   - Only regular files (a symlink is followed): a directory, FIFO, device
//     or socket is refused for what it is. The open cannot block (O_NONBLOCK),
//     so a FIFO named as input is refused at once instead of hanging.
//   - A size cap per kind of input, checked before anything is allocated:
//     /dev/zero or a runaway file cannot exhaust memory.
//   - read(2) into memory, never a memory map: a file that another program
//     truncates while we read it gives an error, not SIGBUS.
//   - A file whose size or modification time changes during the read (being
//     rewritten in place by another program) is refused: "changed while it
//     was read". A file replaced by rename keeps the old contents for us.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace telenano::core {

// `what` names the kind of input in messages ("parameter file"); `max_bytes`
// is the most such a file can need. telenano::FileError (naming the path and
// the reason) when the file is missing, not a regular file, larger than the
// cap, unreadable, or changed while it was read.
std::vector<std::uint8_t> read_input_file(const std::string& path, std::uint64_t max_bytes,
                                          const char* what = "file");
std::string read_input_text(const std::string& path, std::uint64_t max_bytes, const char* what = "file");
// The same into a buffer that is not zeroed first (large height-map files:
// one pass over the bytes); its length in *size.
std::unique_ptr<std::uint8_t[]> read_input_buffer(const std::string& path, std::uint64_t max_bytes, const char* what,
                                                  std::size_t* size);

// The first `count` bytes (fewer when the file is shorter), for telling a
// format by its magic; the same refusals as read_input_file but no size cap.
std::vector<std::uint8_t> read_file_head(const std::string& path, std::size_t count);

// "a directory", "a FIFO", "a character device", ... for the file at `path`
// (symlinks followed); "" when it is a regular file or does not exist.
std::string special_file_kind(const std::string& path);

// Asks the kernel for transparent huge pages (2 MiB) over the whole 2 MiB
// pages inside [data, data + bytes), before the memory is first touched.
// Filling a fresh buffer pays one page fault per 4 KiB page; on a virtual
// machine a fault costs tens of microseconds (64 MiB: ~1 s here, 20-30 ms
// with huge pages; docs/files.md). Advice only: ignored where THP is off.
void advise_huge_pages(const void* data, std::size_t bytes);

// "12 MiB", "4 GiB", "512 bytes": a size cap for messages.
std::string byte_size_text(std::uint64_t bytes);

}  // namespace telenano::core
