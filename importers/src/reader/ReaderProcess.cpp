// The reader process (docs/design.md, "The reader process").
//
// fork + exec, not a bare fork(): the parent is multithreaded (TBB's workers, Qt's threads, the
// viewer's background tasks), and a forked child holds only the forking thread while every lock
// another thread held stays locked forever: TBB's scheduler (OpenVDB and the resamplers run on
// it), HDF5's and VTK's global state, locale and iostream locks. The child would deadlock or
// crash in exactly the code it exists to run. After exec it is a fresh bauvox with one thread.
// posix_spawn does the fork + exec (glibc: clone(CLONE_VM | CLONE_VFORK), so a parent holding
// gigabytes of volumes does not copy its page tables) and runs nothing but dup2/open between the
// two. The limits are set by the child itself after exec, before it opens the file.
//
// The exec is paid once, not per read, through the fork server (ReaderServer.cpp): one
// bauvox-reader started this way, single-threaded, forks each read's child, which then sets the
// same limits on itself. Where the server cannot start or keeps failing, each read is fork + exec.

#include <fcntl.h>
#include <malloc.h>
#include <linux/landlock.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <memory>
#include <mutex>
#include <new>
#include <optional>
#include <thread>

#include "ReaderJobs.hpp"
#include "ReaderServer.hpp"
#include "bauvox/core/Error.hpp"
#include "bauvox/core/MessageText.hpp"
#include "bauvox/core/SizeLimits.hpp"
#include "bauvox/importers/ReaderProcess.hpp"
#include "bauvox/importers/ReaderProtocol.hpp"

extern char** environ;

namespace bauvox::importers {

namespace fs = std::filesystem;

namespace {

constexpr double kDefaultSeconds = 1800.0;
/// The largest request a child accepts (a path and options: small).
constexpr std::uint64_t kMaxRequestBytes = 1u << 20;
/// The largest non-bulk frame the parent accepts (a mesh with tens of millions of triangles fits).
constexpr std::uint64_t kMaxFrameBytes = std::uint64_t{8} << 30;

/// The settings, shared by every thread that reads (the viewer's background tasks).
struct Settings {
    std::mutex mutex;
    fs::path executable;
    ReaderLimits limits;
    std::string lastSandbox;
    ReaderStart lastStart;
};

Settings& settings() {
    static Settings s;
    return s;
}

std::atomic<bool> g_trusted{false};
std::atomic<bool> g_inside{false};
/// The reply of the reader process (in that process only): announceLibrary writes to it.
reader::ReaderChannel* g_reply = nullptr;

/// Error kinds in an error frame.
enum class ErrorKind : std::uint8_t { File = 1, Limit = 2, OutOfMemory = 3, Other = 4 };

using reader::signalName;

std::string mebibytes(std::uint64_t bytes) { return std::to_string(bytes >> 20) + " MiB"; }

std::string seconds(double s) {
    char text[32];
    std::snprintf(text, sizeof text, "%g s", s);
    return text;
}

using reader::MessageReader;
using reader::MessageWriter;

// ---------------------------------------------------------------------------------------------
// The parent's side.

/// A private temporary folder for one child (its only writable place), removed with everything in it.
class PrivateFolder {
public:
    explicit PrivateFolder(const fs::path& file) {
        std::error_code ec;
        fs::path base = fs::temp_directory_path(ec);
        if (ec) base = "/tmp";
        std::string pattern = (base / "bauvox-reader-XXXXXX").string();
        if (!::mkdtemp(pattern.data())) throw FileError(file, std::string("cannot make the reader's temporary folder: ") + std::strerror(errno));
        path_ = pattern;
    }
    ~PrivateFolder() {
        std::error_code ec;
        fs::remove_all(path_, ec);
    }
    PrivateFolder(const PrivateFolder&) = delete;
    PrivateFolder& operator=(const PrivateFolder&) = delete;
    const fs::path& path() const noexcept { return path_; }

private:
    fs::path path_;
};

class Fd {
public:
    Fd() = default;
    explicit Fd(int fd) : fd_(fd) {}
    ~Fd() { reset(); }
    Fd(const Fd&) = delete;
    Fd& operator=(const Fd&) = delete;
    int get() const noexcept { return fd_; }
    void reset() noexcept {
        if (fd_ >= 0) ::close(fd_);
        fd_ = -1;
    }

private:
    int fd_ = -1;
};

/// Why the child ended early, as the parent saw it.
enum class Ending { Running, Cancelled, TimedOut };

/// One running child, spawned (fork + exec) or forked by the fork server: kills and reaps it
/// unless it was reaped already.
class Child {
public:
    explicit Child(pid_t pid) : pid_(pid) {}
    explicit Child(std::unique_ptr<reader::ServerChild> forked) : forked_(std::move(forked)) {}
    ~Child() {
        if (pid_ > 0 || forked_) {
            kill();
            reap();
        }
    }
    Child(const Child&) = delete;
    Child& operator=(const Child&) = delete;
    void kill() {
        if (forked_) {
            forked_->kill();
        } else if (pid_ > 0) {
            ::kill(pid_, SIGKILL);
        }
    }
    /// Waits for the child; its wait status, nullopt when its fork server ended first (the child
    /// died with it).
    std::optional<int> reap() {
        if (forked_) {
            const std::optional<int> status = forked_->reap();
            forked_.reset();
            return status;
        }
        int status = 0;
        while (::waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
        }
        pid_ = -1;
        return status;
    }

private:
    pid_t pid_ = -1;
    std::unique_ptr<reader::ServerChild> forked_;
};

/// The parent's end of the reply pipe: frames and bulk bytes, with the deadline and cancelling
/// checked every 100 ms while waiting.
class ReplyPipe final : public reader::ReplyStream {
public:
    ReplyPipe(const fs::path& file, int fd, Child& child, const ProgressCallback& progress, double wallSeconds)
        : file_(file), fd_(fd), child_(child), progress_(progress),
          deadline_(std::chrono::steady_clock::now() + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                                            std::chrono::duration<double>(wallSeconds))) {}

    /// Reads exactly @p n bytes; false when the pipe ends first (the caller knows whether that
    /// is expected: only before a frame).
    bool read(void* out, std::size_t n) {
        auto* p = static_cast<char*>(out);
        std::size_t got = 0;
        while (got < n) {
            waitReadable();
            const ssize_t r = ::read(fd_, p + got, n - got);
            if (r < 0 && errno == EINTR) continue;
            if (r < 0) throw FileError(file_, std::string("reading from the reader process failed: ") + std::strerror(errno));
            if (r == 0) return false;
            got += static_cast<std::size_t>(r);
        }
        return true;
    }

    MessageReader& header() override { return *header_; }
    void bulk(std::span<std::byte> out) override {
        if (!read(out.data(), out.size())) throw EndedEarly();
    }

    void setHeader(std::string_view payload) { header_.emplace(payload); }
    void reportProgress(double fraction, std::string_view stage) {
        fraction_ = fraction;
        stage_ = stage;
        if (progress_ && !progress_(fraction_, stage_)) {
            ending_ = Ending::Cancelled;
            child_.kill();
            throw Cancelled();
        }
    }
    Ending ending() const noexcept { return ending_; }

    /// Thrown when the pipe ends inside a frame: the child died; its status says why.
    struct EndedEarly {};

private:
    void waitReadable() {
        while (true) {
            // Checked before every wait, so that a child that keeps talking still times out.
            if (std::chrono::steady_clock::now() > deadline_) {
                ending_ = Ending::TimedOut;
                child_.kill();
                throw EndedEarly();
            }
            pollfd p{fd_, POLLIN, 0};
            const int ready = ::poll(&p, 1, 100);
            if (ready > 0) return;
            if (ready < 0 && errno != EINTR) throw FileError(file_, std::string("waiting for the reader process failed: ") + std::strerror(errno));
            if (ready == 0) reportProgress(fraction_, stage_);
        }
    }

    fs::path file_;
    int fd_;
    Child& child_;
    const ProgressCallback& progress_;
    std::chrono::steady_clock::time_point deadline_;
    std::optional<MessageReader> header_;
    double fraction_ = 0.0;
    std::string stage_ = "reading";
    Ending ending_ = Ending::Running;
};

/// Writes the request to the child's standard input without letting a child that is already
/// gone raise SIGPIPE in bauvox (the write then fails with EPIPE, and the child's status says why).
void writeRequest(int fd, const std::string& bytes) {
    sigset_t pipeSignal, previous;
    sigemptyset(&pipeSignal);
    sigaddset(&pipeSignal, SIGPIPE);
    pthread_sigmask(SIG_BLOCK, &pipeSignal, &previous);
    const std::uint64_t size = bytes.size();
    std::string framed(reinterpret_cast<const char*>(&size), sizeof size);
    framed += bytes;
    const char* p = framed.data();
    std::size_t left = framed.size();
    bool broken = false;
    while (left > 0) {
        const ssize_t w = ::write(fd, p, left);
        if (w < 0 && errno == EINTR) continue;
        if (w <= 0) {
            broken = errno == EPIPE;
            break;
        }
        p += w;
        left -= static_cast<std::size_t>(w);
    }
    if (broken) {
        const timespec zero{0, 0};
        while (sigtimedwait(&pipeSignal, nullptr, &zero) > 0) {
        }
    }
    pthread_sigmask(SIG_SETMASK, &previous, nullptr);
}

/// The error for a child that ended without an answer, from how it ended.
FileError endingError(const fs::path& file, std::optional<int> known, Ending ending, const std::string& library, const ReaderLimits& limits) {
    if (ending == Ending::TimedOut) {
        return FileError(file, "reading it took longer than the reader's time limit of " + seconds(limits.wallSeconds) +
                                   " (BAUVOX_READER_TIMEOUT_S sets it)");
    }
    if (!known) return FileError(file, "the reader process ended without a result: the fork server it came from ended");
    const int status = *known;
    if (WIFSIGNALED(status)) {
        const int sig = WTERMSIG(status);
        if (sig == SIGXCPU) return FileError(file, "reading it used more than the reader's CPU-time limit of " + seconds(limits.cpuSeconds));
        if (sig == SIGKILL) {
            return FileError(file, "the reader process was killed (SIGKILL) while reading it, probably because the system ran out of memory");
        }
        return FileError(file, library + " crashed while reading it (" + signalName(sig) + "); the file is probably damaged");
    }
    if (WIFEXITED(status) && WEXITSTATUS(status) != 0) {
        return FileError(file, "the reader process ended without a result (exit status " + std::to_string(WEXITSTATUS(status)) + ")");
    }
    return FileError(file, "the reader process ended without a result");
}

/// Copies what the child wrote to its standard error (library warnings, IFC++'s problems) to ours.
void forwardStandardError(const fs::path& log) {
    std::ifstream in(log, std::ios::binary);
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (!text.empty()) std::fwrite(text.data(), 1, text.size(), stderr);
}

// ---------------------------------------------------------------------------------------------
// The child's side.

/// VmSize of this process in bytes (0 when unknown).
std::uint64_t addressSpaceInUse() {
    std::ifstream status("/proc/self/status");
    std::string line;
    while (std::getline(status, line)) {
        if (line.rfind("VmSize:", 0) == 0) return std::strtoull(line.c_str() + 7, nullptr, 10) * 1024;
    }
    return 0;
}

void setLimit(int resource, rlim_t soft, rlim_t hard) {
    rlimit current{};
    if (::getrlimit(resource, &current) != 0) return;
    // An existing stricter limit stays.
    if (current.rlim_max != RLIM_INFINITY) {
        soft = std::min(soft, current.rlim_max);
        hard = std::min(hard, current.rlim_max);
    }
    const rlimit wanted{soft, hard};
    ::setrlimit(resource, &wanted);
}

/// Restricts new files and every change to the file system to @p folder with Landlock, where the
/// kernel offers it (checked here, at run time). @returns what was done, for lastReaderSandbox.
std::string sandboxFileSystem(const fs::path& folder) {
    const long abi = ::syscall(SYS_landlock_create_ruleset, nullptr, 0, LANDLOCK_CREATE_RULESET_VERSION);
    if (abi < 0) {
        const int e = errno;
        return std::string("no Landlock (") + (e == ENOSYS ? "the kernel lacks it" : e == EOPNOTSUPP ? "disabled in this kernel" : std::strerror(e)) +
               "): new files are not restricted";
    }
    std::uint64_t handled = LANDLOCK_ACCESS_FS_WRITE_FILE | LANDLOCK_ACCESS_FS_REMOVE_DIR | LANDLOCK_ACCESS_FS_REMOVE_FILE |
                            LANDLOCK_ACCESS_FS_MAKE_CHAR | LANDLOCK_ACCESS_FS_MAKE_DIR | LANDLOCK_ACCESS_FS_MAKE_REG |
                            LANDLOCK_ACCESS_FS_MAKE_SOCK | LANDLOCK_ACCESS_FS_MAKE_FIFO | LANDLOCK_ACCESS_FS_MAKE_BLOCK |
                            LANDLOCK_ACCESS_FS_MAKE_SYM;
#ifdef LANDLOCK_ACCESS_FS_REFER
    if (abi >= 2) handled |= LANDLOCK_ACCESS_FS_REFER;
#endif
#ifdef LANDLOCK_ACCESS_FS_TRUNCATE
    if (abi >= 3) handled |= LANDLOCK_ACCESS_FS_TRUNCATE;
#endif
    landlock_ruleset_attr attr{};
    attr.handled_access_fs = handled;
    const int ruleset = static_cast<int>(::syscall(SYS_landlock_create_ruleset, &attr, sizeof attr, 0));
    if (ruleset < 0) return std::string("no Landlock (creating the rule set failed: ") + std::strerror(errno) + ")";
    const Fd rules(ruleset);
    const Fd dir(::open(folder.c_str(), O_PATH | O_CLOEXEC));
    landlock_path_beneath_attr beneath{};
    beneath.allowed_access = handled;
    beneath.parent_fd = dir.get();
    if (dir.get() < 0 || ::syscall(SYS_landlock_add_rule, rules.get(), LANDLOCK_RULE_PATH_BENEATH, &beneath, 0) != 0 ||
        ::prctl(PR_SET_NO_NEW_PRIVS, 1, 0, 0, 0) != 0 || ::syscall(SYS_landlock_restrict_self, rules.get(), 0) != 0) {
        return std::string("no Landlock (restricting failed: ") + std::strerror(errno) + ")";
    }
    return "Landlock ABI " + std::to_string(abi) + ": new files only in the private folder";
}

std::map<std::string, reader::ReaderJob, std::less<>>& jobs() {
    static std::map<std::string, reader::ReaderJob, std::less<>> table = [] {
        std::map<std::string, reader::ReaderJob, std::less<>> t;
        detail::addImporterJobs(t);
        return t;
    }();
    return table;
}

}  // namespace

ReaderLimits effectiveReaderLimits() {
    ReaderLimits l;
    {
        const std::lock_guard lock(settings().mutex);
        l = settings().limits;
    }
    if (l.memoryBytes == 0) l.memoryBytes = volumeMemoryLimit();
    if (!(l.cpuSeconds > 0.0)) l.cpuSeconds = kDefaultSeconds;
    if (!(l.wallSeconds > 0.0)) {
        l.wallSeconds = kDefaultSeconds;
        if (const char* env = std::getenv("BAUVOX_READER_TIMEOUT_S")) {
            const double v = std::strtod(env, nullptr);
            if (v > 0.0 && std::isfinite(v)) l.wallSeconds = v;
        }
    }
    return l;
}

void setReaderLimits(const ReaderLimits& limits) {
    const std::lock_guard lock(settings().mutex);
    settings().limits = limits;
}

void setReaderExecutable(const fs::path& executable) {
    const std::lock_guard lock(settings().mutex);
    settings().executable = executable;
}

const fs::path& readerExecutable() {
    const std::lock_guard lock(settings().mutex);
    return settings().executable;
}

void setTrustedReads(bool trusted) { g_trusted = trusted; }
bool trustedReads() { return g_trusted; }
bool insideReaderProcess() { return g_inside; }

bool readsInReaderProcess() { return !g_trusted && !g_inside && !readerExecutable().empty(); }

std::string lastReaderSandbox() {
    const std::lock_guard lock(settings().mutex);
    return settings().lastSandbox;
}

ReaderStart lastReaderStart() {
    const std::lock_guard lock(settings().mutex);
    return settings().lastStart;
}

void startReaderServer() {
    if (readsInReaderProcess()) reader::startServer(readerExecutable());
}

void setReaderServerEnabled(bool enabled) { reader::setServerEnabled(enabled); }

long readerServerPid() { return reader::serverPid(); }

int runReaderServer(const char* parentPid) {
    const long parent = parentPid ? std::strtol(parentPid, nullptr, 10) : 0;
    if (parent <= 0) {
        std::fputs("bauvox-reader: __reader-server is started by bauvox\n", stderr);
        return 2;
    }
    g_inside = true;
    return reader::runServer(static_cast<pid_t>(parent));
}

namespace reader {

void registerReaderJob(std::string_view name, ReaderJob job) { jobs()[std::string(name)] = job; }

void announceLibrary(std::string_view name) {
    if (g_reply) g_reply->library(name);
}

void runReaderJob(const fs::path& file, std::string_view job, const MessageWriter& request, const ProgressCallback& progress,
                  const std::function<void(ReplyStream&)>& receive) {
    const ReaderLimits limits = effectiveReaderLimits();
    const fs::path executable = readerExecutable();
    reportProgress(progress, 0.0, "reading");
    PrivateFolder folder(file);
    const fs::path log = folder.path() / "stderr.txt";

    MessageWriter whole;
    whole.text(job);
    whole.text(file.string());
    whole.u64(volumeMemoryLimit());
    whole.u64(limits.memoryBytes);
    whole.f64(limits.cpuSeconds);
    whole.text(folder.path().string());
    whole.raw(request.bytes().data(), request.bytes().size());

    int in[2], out[2];
    if (::pipe2(in, O_CLOEXEC) != 0) throw FileError(file, std::string("cannot start the reader process: ") + std::strerror(errno));
    const Fd inRead(in[0]);
    Fd inWrite(in[1]);
    if (::pipe2(out, O_CLOEXEC) != 0) throw FileError(file, std::string("cannot start the reader process: ") + std::strerror(errno));
    Fd outRead(out[0]), outWrite(out[1]);
    // A bigger pipe: fewer wake-ups for the voxels (best effort).
    ::fcntl(outRead.get(), F_SETPIPE_SZ, 1 << 20);

    // The child's standard error goes to a file in the private folder (forwarded after a read).
    const Fd logFile(::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0600));
    if (logFile.get() < 0) throw FileError(file, std::string("cannot start the reader process: ") + std::strerror(errno));
    ReaderStart start;
    std::optional<Child> started;
    if (reader::serverEnabled()) {
        reader::ServerFork forked = reader::forkFromServer(executable, inRead.get(), outWrite.get(), logFile.get());
        start.how = std::move(forked.note);
        if (forked.child) {
            start.serverPid = forked.serverPid;
            start.childPid = forked.child->pid();
            started.emplace(std::move(forked.child));
        }
    } else {
        start.how = "fork + exec per read (the fork server is off)";
    }
    if (!started) {
        posix_spawn_file_actions_t actions;
        posix_spawn_file_actions_init(&actions);
        posix_spawn_file_actions_adddup2(&actions, inRead.get(), STDIN_FILENO);
        posix_spawn_file_actions_adddup2(&actions, outWrite.get(), STDOUT_FILENO);
        posix_spawn_file_actions_adddup2(&actions, logFile.get(), STDERR_FILENO);
        std::string exe = executable.string();
        std::string command = "__reader";
        char* argv[] = {exe.data(), command.data(), nullptr};
        pid_t pid = 0;
        const int spawned = ::posix_spawn(&pid, exe.c_str(), &actions, nullptr, argv, environ);
        posix_spawn_file_actions_destroy(&actions);
        if (spawned != 0) {
            throw FileError(file, "cannot start the reader process " + quoteForMessage(exe) + ": " + std::strerror(spawned));
        }
        start.childPid = pid;
        started.emplace(pid);
    }
    {
        const std::lock_guard lock(settings().mutex);
        settings().lastStart = start;
    }
    Child& child = *started;
    outWrite.reset();
    writeRequest(inWrite.get(), whole.bytes());
    inWrite.reset();

    ReplyPipe pipe(file, outRead.get(), child, progress, limits.wallSeconds);
    // Until the child names the library (classifying the file may crash too).
    std::string library = "the file's reader";
    std::optional<FileError> fault;
    std::optional<LimitError> limit;
    bool answered = false;
    try {
        while (!answered) {
            char tag = 0;
            if (!pipe.read(&tag, 1)) break;
            std::uint64_t size = 0;
            if (!pipe.read(&size, sizeof size)) throw ReplyPipe::EndedEarly();
            if (size > kMaxFrameBytes) throw reader::MalformedMessage();
            std::string payload(static_cast<std::size_t>(size), '\0');
            if (!pipe.read(payload.data(), payload.size())) throw ReplyPipe::EndedEarly();
            MessageReader frame(payload);
            switch (tag) {
            case 'P': {
                const double fraction = frame.f64();
                pipe.reportProgress(fraction, frame.text());
                break;
            }
            case 'L': library = frame.text(); break;
            case 'S': {
                const std::lock_guard lock(settings().mutex);
                settings().lastSandbox = frame.text();
                break;
            }
            case 'R':
                pipe.setHeader(payload);
                receive(pipe);
                answered = true;
                break;
            case 'E': {
                const auto kind = static_cast<ErrorKind>(frame.u8());
                const fs::path at = frame.text();
                const std::string message = frame.text();
                switch (kind) {
                case ErrorKind::File: fault.emplace(at, message); break;
                case ErrorKind::Limit: limit.emplace(message); break;
                case ErrorKind::OutOfMemory:
                    fault.emplace(file, "reading it needs more memory than the limit of " + mebibytes(limits.memoryBytes) +
                                            " (BAUVOX_MEMORY_LIMIT_MB raises bauvox's memory cap)");
                    break;
                case ErrorKind::Other: fault.emplace(file, message); break;
                }
                if (!fault && !limit) fault.emplace(file, "the reader process sent a malformed reply");
                answered = true;
                break;
            }
            default: throw reader::MalformedMessage();
            }
        }
    } catch (const ReplyPipe::EndedEarly&) {
        answered = false;
    } catch (const reader::MalformedMessage&) {
        // The child's memory may be damaged; how it ends says more.
        if (!fault) fault.emplace(file, "the reader process sent a malformed reply");
    }
    // Anything else (Cancelled, the parent's own cap refusing the volume's buffer, the receiver's
    // errors) goes to the caller; the Child kills and reaps the process on the way.
    outRead.reset();
    const std::optional<int> status = child.reap();
    if (pipe.ending() == Ending::Cancelled) throw Cancelled();
    const bool crashed = (status && WIFSIGNALED(*status)) || pipe.ending() == Ending::TimedOut;
    if (crashed || (!answered && !fault && !limit)) throw endingError(file, status, pipe.ending(), library, limits);
    if (limit) throw *limit;
    if (fault) throw *fault;
    forwardStandardError(log);
}

// --- ReaderChannel --------------------------------------------------------------------------

void ReaderChannel::write(const void* data, std::size_t n) {
    const char* p = static_cast<const char*>(data);
    while (n > 0) {
        const ssize_t w = ::write(fd_, p, n);
        if (w < 0 && errno == EINTR) continue;
        if (w <= 0) ::_exit(3);  // the parent is gone
        p += w;
        n -= static_cast<std::size_t>(w);
    }
}

void ReaderChannel::frame(char tag, std::string_view payload) {
    const std::uint64_t size = payload.size();
    write(&tag, 1);
    write(&size, sizeof size);
    write(payload.data(), payload.size());
}

void ReaderChannel::progress(double fraction, std::string_view stage) {
    if (std::abs(fraction - lastFraction_) < 0.005 && stage == lastStage_) return;
    lastFraction_ = fraction;
    lastStage_ = stage;
    MessageWriter m;
    m.f64(fraction);
    m.text(stage);
    frame('P', m.bytes());
}

ProgressCallback ReaderChannel::progressCallback() {
    return [this](double fraction, std::string_view stage) {
        progress(fraction, stage);
        return true;
    };
}

void ReaderChannel::library(std::string_view name) {
    MessageWriter m;
    m.text(name);
    frame('L', m.bytes());
}

void ReaderChannel::result(const MessageWriter& header) { frame('R', header.bytes()); }

void ReaderChannel::bulk(std::span<const std::byte> bytes) { write(bytes.data(), bytes.size()); }

void ReaderChannel::error(std::uint8_t kind, const fs::path& file, std::string_view message) {
    MessageWriter m;
    m.u8(kind);
    m.text(file.string());
    m.text(message);
    frame('E', m.bytes());
}

}  // namespace reader

int runReaderProcess() {
    g_inside = true;
    // Die with the parent (a viewer that is closed does not leave readers behind).
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);
    // A crash must end the child by its signal, which the parent names; under the sanitizers their
    // handlers would otherwise turn it into a report and exit status 1 (the sanitizer build in CI).
    for (const int crash : {SIGSEGV, SIGBUS, SIGFPE, SIGILL}) ::signal(crash, SIG_DFL);
    reader::ReaderChannel reply(STDOUT_FILENO);
    g_reply = &reply;
    std::uint64_t size = 0;
    std::string request;
    if (std::fread(&size, sizeof size, 1, stdin) != 1 || size > kMaxRequestBytes) return 2;
    request.resize(static_cast<std::size_t>(size));
    if (std::fread(request.data(), 1, request.size(), stdin) != request.size()) return 2;
    fs::path file;
    try {
        MessageReader in(request);
        const std::string job = in.text();
        file = in.text();
        const std::uint64_t cap = in.u64();
        const std::uint64_t memory = in.u64();
        const double cpu = in.f64();
        const fs::path folder = in.text();
        setVolumeMemoryLimit(cap);
        ::setenv("TMPDIR", folder.c_str(), 1);
        // No core files from a crash, CPU time, then the address space: what the program itself
        // occupies now plus the memory the read may use.
        setLimit(RLIMIT_CORE, 0, 0);
        const auto cpuLimit = static_cast<rlim_t>(std::ceil(cpu));
        setLimit(RLIMIT_CPU, cpuLimit, cpuLimit + 5);
        // One malloc arena: each thread's own arena would reserve 64 MiB of address space.
        ::mallopt(M_ARENA_MAX, 1);
        const std::uint64_t base = addressSpaceInUse();
        // Headroom for the stacks of the threads a library starts (TBB: one per core).
        const std::uint64_t headroom = (std::uint64_t{128} << 20) + (std::uint64_t{8} << 20) * std::max(1u, std::thread::hardware_concurrency());
        setLimit(RLIMIT_AS, static_cast<rlim_t>(base + memory + headroom), static_cast<rlim_t>(base + memory + headroom));
        reply.frame('S', [&] {
            MessageWriter m;
            m.text(sandboxFileSystem(folder));
            return m.bytes();
        }());
        const auto found = jobs().find(job);
        if (found == jobs().end()) throw Error("the reader process has no job " + quoteForMessage(job));
        found->second(file, in, reply);
    } catch (const FileError& e) {
        reply.error(static_cast<std::uint8_t>(ErrorKind::File), e.file(), e.reason());
    } catch (const LimitError& e) {
        reply.error(static_cast<std::uint8_t>(ErrorKind::Limit), file, e.what());
    } catch (const std::bad_alloc&) {
        reply.error(static_cast<std::uint8_t>(ErrorKind::OutOfMemory), file, "");
    } catch (const std::exception& e) {
        reply.error(static_cast<std::uint8_t>(ErrorKind::Other), file, e.what());
    }
    std::fflush(stderr);
    // No static destructors: a library the file damaged may crash in them, after the answer.
    ::_exit(0);
}

}  // namespace bauvox::importers
