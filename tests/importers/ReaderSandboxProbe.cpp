// A reader executable for ReaderProcessTest's sandbox checks: bauvox's own reader process
// (runReaderProcess, the same limits and Landlock rules) with one more job, "try-writes", that
// tries to write where a library parsing a hostile file might, and "hold", a read that reports
// half its progress and then takes 30 s (for the fork server's death mid-read). bauvox itself has
// no such jobs.

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>

#include "bauvox/importers/ReaderProcess.hpp"
#include "bauvox/importers/ReaderProtocol.hpp"

namespace {

using namespace bauvox::importers;

/// Request: a count, then for each a path (`TMPDIR/name`: in the read's private folder) and
/// whether to create it (else to truncate an existing file). Result: the errno of each attempt, 0 where the write went through.
void tryWrites(const std::filesystem::path&, reader::MessageReader& request, reader::ReaderChannel& reply) {
    const std::uint64_t n = request.u64();
    reader::MessageWriter result;
    result.u64(n);
    for (std::uint64_t i = 0; i < n; ++i) {
        std::string path = request.text();
        // "TMPDIR/name": inside the private folder the parent made for this read.
        if (path.starts_with("TMPDIR/")) {
            const char* folder = std::getenv("TMPDIR");
            path = std::string(folder ? folder : "/nonexistent") + path.substr(6);
        }
        const bool create = request.flag();
        const int fd = ::open(path.c_str(), create ? (O_WRONLY | O_CREAT | O_EXCL) : (O_WRONLY | O_TRUNC), 0600);
        const int error = fd < 0 ? errno : 0;
        if (fd >= 0) {
            (void)!::write(fd, "written", 7);
            ::close(fd);
        }
        result.u64(static_cast<std::uint64_t>(error));
    }
    reply.result(result);
}

/// Reports 0.5 ("holding"), then waits 30 s before an empty result: a read in progress.
void hold(const std::filesystem::path&, reader::MessageReader&, reader::ReaderChannel& reply) {
    reply.progress(0.5, "holding");
    ::sleep(30);
    reply.result(reader::MessageWriter());
}

void registerJobs() {
    reader::registerReaderJob("try-writes", &tryWrites);
    reader::registerReaderJob("hold", &hold);
}

}  // namespace

int main(int argc, char** argv) {
    if (argc == 2 && std::string_view(argv[1]) == "__reader") {
        registerJobs();
        return runReaderProcess();
    }
    // Its fork server: the children it forks inherit the jobs.
    if (argc == 3 && std::string_view(argv[1]) == "__reader-server") {
        registerJobs();
        return runReaderServer(argv[2]);
    }
    return 2;
}
