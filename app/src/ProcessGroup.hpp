#pragma once

#include <cstddef>
#include <vector>

#include "bauvox/core/Image.hpp"

namespace bauvox::app {

/// The processes one `bauvox animate` runs in: the MPI world when bauvox was built with MPI and
/// started by a launcher (`mpirun -n N bauvox ...`), else this process alone (rank 0 of 1; MPI is
/// not even initialised, so a plain run needs no MPI runtime).
class ProcessGroup {
public:
    ProcessGroup();
    /// Finalises MPI if it was initialised.
    ~ProcessGroup();
    ProcessGroup(const ProcessGroup&) = delete;
    ProcessGroup& operator=(const ProcessGroup&) = delete;

    int rank() const noexcept { return rank_; }
    int size() const noexcept { return size_; }
    /// Whether this build can run under MPI at all.
    static bool mpiBuiltIn() noexcept;

    /// Every rank's @p ok, in rank order (collective: every rank must call it).
    std::vector<bool> gather(bool ok) const;
    /// Sends @p image to rank @p to (blocking; messages to one rank arrive in the order sent).
    void send(const Image& image, int to) const;
    /// Receives the next image from rank @p from into a @p width x @p height image.
    Image receive(int from, int width, int height) const;
    /// Ends every rank's process with @p code (MPI_Abort): a rank that fails while the others wait
    /// for its frames must not leave them hanging.
    [[noreturn]] void abort(int code) const;

private:
    int rank_ = 0;
    int size_ = 1;
    bool initialised_ = false;
};

}  // namespace bauvox::app
