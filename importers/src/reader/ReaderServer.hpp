#pragma once

// The reader's fork server (docs/design.md, "The reader process"): one bauvox-reader started once
// (fork + exec, so a fresh single-threaded process with the readers' libraries loaded) that
// fork()s a child per read. Internal to ReaderProcess.cpp; the public switches are in
// ReaderProcess.hpp.

#include <sys/types.h>

#include <filesystem>
#include <memory>
#include <optional>
#include <string>

namespace bauvox::importers::reader {

/// "SIGSEGV" for a signal number (sigabbrev_np), else "signal N": how the reader's errors and the
/// server's diagnostics name a child's end.
std::string signalName(int sig);

/// A read's child forked by the server. The socket is this read's own line to the server: a 'K'
/// on it (or closing it) makes the server kill the child, and the server writes the child's wait
/// status on it once it has reaped it. The server is the child's parent and reaps it only after
/// it ended, so the pid the server kills is never a reused one.
class ServerChild {
public:
    ServerChild(int socket, pid_t pid) noexcept : socket_(socket), pid_(pid) {}
    ~ServerChild();
    ServerChild(const ServerChild&) = delete;
    ServerChild& operator=(const ServerChild&) = delete;

    pid_t pid() const noexcept { return pid_; }
    /// Asks the server to kill the child (SIGKILL); it does nothing once the child was reaped.
    void kill() noexcept;
    /// Waits for the server's report of the child's end: its wait status; nullopt when the server
    /// ended first (the child then died with it: PR_SET_PDEATHSIG).
    std::optional<int> reap();

private:
    int socket_;
    pid_t pid_;
};

/// What asking the server for a child gave.
struct ServerFork {
    /// The child, or null: fork + exec this read instead (`note` says why).
    std::unique_ptr<ServerChild> child;
    pid_t serverPid = 0;
    /// How the child started, for lastReaderStart(): "fork server", "fork server (restarted: ...)",
    /// or why there is none.
    std::string note;
};

/// Asks the fork server of @p executable (started now when there is none, or the one running was
/// started with another executable, working folder or environment; restarted once when it is
/// found dead) to fork a child whose standard input, output and error are @p in, @p out and
/// @p err. Thread-safe.
ServerFork forkFromServer(const std::filesystem::path& executable, int in, int out, int err);

/// Starts the server of @p executable in the background (the first read waits for it).
void startServer(const std::filesystem::path& executable);

/// The running server's pid, 0 when none.
pid_t serverPid();

/// Whether reads go through the server: true unless setServerEnabled(false) or
/// BAUVOX_READER_SERVER=0.
bool serverEnabled();
void setServerEnabled(bool enabled);

/// `EXE __reader-server PARENT`: the server's loop on the socket at fd 3. @returns the exit status.
int runServer(pid_t parent);

}  // namespace bauvox::importers::reader
