#pragma once
// What `-o FILE` (or /output/file) may name, checked before the case is set up: a run writes
// FILE.partial, renames it onto FILE and writes FILE's .xmf beside it, so each of the three must
// be absent or a regular file (a missing or read-only folder is reported when the file is
// created, also before the first step). A device node, a directory or a FIFO is
// never replaced (OutputError, exit status 3, saying what it is). `-o /dev/null` asks for no
// output, as `--no-output` does: the node is not touched.
#include <string>

namespace io {

// Whether `path` is the null device (the user discards the results).
bool is_null_device(const std::string& path);

// OutputError when a run could not write its results to `path`: the reason, the kind of file
// found, and the way out (--no-output).
void check_output_target(const std::string& path);

}  // namespace io
