#include "ProcessGroup.hpp"

#include <cstdlib>
#include <limits>

#include "bauvox/core/Error.hpp"

#if BAUVOX_WITH_MPI
#include <mpi.h>
#endif

namespace bauvox::app {

namespace {

#if BAUVOX_WITH_MPI
/// True when a launcher started this process as one of several (Open MPI, PMI/PMIx launchers).
bool launchedByMpi() {
    for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_SIZE", "PMI_RANK"}) {
        if (std::getenv(name)) return true;
    }
    return false;
}

void check(int rc, const char* what) {
    if (rc != MPI_SUCCESS) throw Error(std::string("MPI: ") + what + " failed");
}
#endif

}  // namespace

bool ProcessGroup::mpiBuiltIn() noexcept { return BAUVOX_WITH_MPI != 0; }

ProcessGroup::ProcessGroup() {
#if BAUVOX_WITH_MPI
    if (!launchedByMpi()) return;
    check(MPI_Init(nullptr, nullptr), "MPI_Init");
    initialised_ = true;
    // Errors come back as codes (and become exceptions) instead of ending the job silently.
    MPI_Comm_set_errhandler(MPI_COMM_WORLD, MPI_ERRORS_RETURN);
    check(MPI_Comm_rank(MPI_COMM_WORLD, &rank_), "MPI_Comm_rank");
    check(MPI_Comm_size(MPI_COMM_WORLD, &size_), "MPI_Comm_size");
#endif
}

ProcessGroup::~ProcessGroup() {
#if BAUVOX_WITH_MPI
    if (initialised_) MPI_Finalize();
#endif
}

std::vector<bool> ProcessGroup::gather(bool ok) const {
    std::vector<bool> out{ok};
#if BAUVOX_WITH_MPI
    if (initialised_) {
        const int mine = ok ? 1 : 0;
        std::vector<int> all(static_cast<std::size_t>(size_));
        check(MPI_Allgather(&mine, 1, MPI_INT, all.data(), 1, MPI_INT, MPI_COMM_WORLD), "MPI_Allgather");
        out.assign(all.begin(), all.end());
    }
#endif
    return out;
}

void ProcessGroup::send([[maybe_unused]] const Image& image, [[maybe_unused]] int to) const {
#if BAUVOX_WITH_MPI
    if (image.rgba.size() > static_cast<std::size_t>(std::numeric_limits<int>::max())) throw Error("MPI: a frame is too large to send");
    check(MPI_Send(image.rgba.data(), static_cast<int>(image.rgba.size()), MPI_BYTE, to, 0, MPI_COMM_WORLD), "MPI_Send of a frame");
#else
    throw Error("this bauvox was built without MPI");
#endif
}

Image ProcessGroup::receive([[maybe_unused]] int from, int width, int height) const {
    Image image(width, height);
#if BAUVOX_WITH_MPI
    MPI_Status status;
    check(MPI_Recv(image.rgba.data(), static_cast<int>(image.rgba.size()), MPI_BYTE, from, 0, MPI_COMM_WORLD, &status),
          "MPI_Recv of a frame");
    int count = 0;
    MPI_Get_count(&status, MPI_BYTE, &count);
    if (static_cast<std::size_t>(count) != image.rgba.size()) throw Error("MPI: a frame from rank " + std::to_string(from) + " has the wrong size");
#else
    throw Error("this bauvox was built without MPI");
#endif
    return image;
}

void ProcessGroup::abort(int code) const {
#if BAUVOX_WITH_MPI
    if (initialised_) MPI_Abort(MPI_COMM_WORLD, code);
#endif
    std::exit(code);
}

}  // namespace bauvox::app
