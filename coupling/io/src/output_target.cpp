#include "io/output_target.hpp"

#include <sys/stat.h>

#include <filesystem>
#include <system_error>

#include "io/result_file.hpp"

namespace io {

namespace fs = std::filesystem;

namespace {

const char* kind_of(fs::file_type t) {
  switch (t) {
    case fs::file_type::directory: return "a directory";
    case fs::file_type::character: return "a character device";
    case fs::file_type::block: return "a block device";
    case fs::file_type::fifo: return "a FIFO";
    case fs::file_type::socket: return "a socket";
    default: return "not a regular file";
  }
}

// OutputError when `path` exists and is anything but a regular file (links followed).
void regular_or_absent(const fs::path& path, const std::string& role) {
  std::error_code ec;
  const fs::file_status s = fs::status(path, ec);
  if (ec || s.type() == fs::file_type::not_found || s.type() == fs::file_type::regular) return;
  throw OutputError("cannot write the results to " + role + path.string() + ": it is " + kind_of(s.type()) +
                    ", which a run never replaces (--no-output runs without a result file)");
}

}  // namespace

bool is_null_device(const std::string& path) {
  struct stat given {}, null {};
  return stat(path.c_str(), &given) == 0 && stat("/dev/null", &null) == 0 && S_ISCHR(given.st_mode) &&
         given.st_rdev == null.st_rdev;
}

void check_output_target(const std::string& path) {
  const fs::path target(path);
  regular_or_absent(target, "");
  regular_or_absent(path + ".partial", "the file built first, ");
  fs::path xmf = target;
  xmf.replace_extension(".xmf");
  regular_or_absent(xmf, "the XDMF sidecar, ");
}

}  // namespace io
