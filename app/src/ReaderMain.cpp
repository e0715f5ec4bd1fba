// `bauvox-reader`: the reader process bauvox starts for every read of a user's file (docs/design.md,
// "The reader process"). The same readers as bauvox (importers and `info`'s description), without
// Qt, the renderer or the viewer: about half of bauvox's shared libraries, so each read starts
// faster and the child's memory before it opens the file is smaller (docs/performance.md).

#include <cstdio>
#include <string_view>

#include "bauvox/importers/ReaderProcess.hpp"

int main(int argc, char** argv) {
    if (argc == 2 && std::string_view(argv[1]) == "__reader") return bauvox::importers::runReaderProcess();
    // The fork server: started once, forks the child of each read (ReaderProcess.hpp).
    if (argc == 3 && std::string_view(argv[1]) == "__reader-server") return bauvox::importers::runReaderServer(argv[2]);
    std::fputs("bauvox-reader: started by bauvox for each file it reads; not a command of its own (see bauvox --help)\n", stderr);
    return 2;
}
