#pragma once

// The reader process: every read of a file the user brings runs in a child process with limits,
// so that a crash or a runaway allocation inside a library (libhdf5, OpenVDB, VTK, Assimp,
// IFC++) becomes an error message instead of taking bauvox down (docs/design.md, "The reader
// process").

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <string_view>

#include "bauvox/core/Progress.hpp"

namespace bauvox::importers {

/// What the reader process may use. Every read gets these (setReaderLimits); 0 means "the default".
struct ReaderLimits {
    /// Memory the reader may allocate on top of the program itself (RLIMIT_AS over the child's
    /// size at start). 0: volumeMemoryLimit(), bauvox's memory cap.
    std::uint64_t memoryBytes = 0;
    /// CPU time (RLIMIT_CPU), seconds. 0: 1800.
    double cpuSeconds = 0.0;
    /// Wall-clock time before the parent kills the child, seconds. 0: 1800; the environment
    /// variable BAUVOX_READER_TIMEOUT_S overrides the default.
    double wallSeconds = 0.0;
};

/// The limits with their defaults filled in.
ReaderLimits effectiveReaderLimits();
void setReaderLimits(const ReaderLimits& limits);

/// The executable started as the reader process (`EXE __reader`). bauvox names itself at start;
/// test binaries name the bauvox they were built with. Empty (the default): every read runs in
/// the calling process.
void setReaderExecutable(const std::filesystem::path& executable);
const std::filesystem::path& readerExecutable();

/// True: read files in the calling process even when a reader executable is set (`--trusted`,
/// the viewer's File ▸ Read files in this process). Process-wide. A scene file cannot set it:
/// it is as untrusted as the files it names.
void setTrustedReads(bool trusted);
bool trustedReads();

/// Whether reads go through the reader process now: an executable is set, reads are not
/// trusted, and this is not the reader process itself.
bool readsInReaderProcess();

/// True inside the reader process (reads there run directly).
bool insideReaderProcess();

/// How the last reader process that started sandboxed its file system ("Landlock ABI 3", or why
/// none: "no Landlock (the kernel does not offer it)"). Empty before the first. For `bauvox
/// bench` and the docs.
std::string lastReaderSandbox();

/// How the last read's child started (the fork server's diagnostics, like lastReaderSandbox).
struct ReaderStart {
    /// "fork server"; "fork server (restarted: why)" when the server was found dead or stale;
    /// "fork + exec per read (why)" when there is no server to fork from (off, or it could not
    /// start), "fork + exec for this read (why)" when a restarted one failed too. Empty before the first.
    std::string how;
    /// The fork server the child came from; 0 for fork + exec.
    long serverPid = 0;
    /// The child that read the file.
    long childPid = 0;
};
ReaderStart lastReaderStart();

/// Starts the fork server for the reader executable now, in the background, so that its start
/// overlaps the caller's (bauvox's main); the first read waits for it. Without it the first read
/// starts it. Does nothing when reads do not go through the reader process.
void startReaderServer();

/// Whether reads fork their child from the fork server (true, the default, unless
/// BAUVOX_READER_SERVER=0) or fork + exec the reader executable per read. false stops the server;
/// true gives a server that failed to start a fresh chance.
void setReaderServerEnabled(bool enabled);

/// The running fork server's pid; 0 when none runs.
long readerServerPid();

/// The internal command `EXE __reader-server PARENT_PID`: the fork server's loop on the socket at
/// fd 3 (docs/design.md, "The reader process"). @returns the exit status.
int runReaderServer(const char* parentPid);

/// The internal command `bauvox __reader`: reads one request from standard input, runs it under
/// its limits and writes the reply to standard output. @returns the exit status.
int runReaderProcess();

}  // namespace bauvox::importers
