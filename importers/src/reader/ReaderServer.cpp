// The reader's fork server (ReaderServer.hpp; docs/design.md, "The reader process").
//
// Why a fork here is safe where ReaderProcess.cpp refuses one: the server is a fresh program
// (posix_spawn + exec of bauvox-reader) that never reads a file and never starts a thread; it
// checks that it has one thread before every fork. A fork of a single-threaded process holds no
// lock another thread held. The child then does exactly what `bauvox-reader __reader` does after
// exec (runReaderProcess: its limits, Landlock, the request on stdin, the reply on stdout); only
// the program's start is shared.
//
// Messages are SOCK_SEQPACKET datagrams: a tag byte and its payload.
//   server -> bauvox, on the server's socket: 'R' pid (ready) | 'X' text (refused)
//   bauvox -> server, on the server's socket: 'F' with SCM_RIGHTS [read socket, stdin, stdout, stderr]
//   server -> bauvox, on the read's socket:   'P' pid (forked) | 'X' text (could not) | 'W' wait status
//   bauvox -> server, on the read's socket:   'K' (kill the child; closing the socket does too)

#include "ReaderServer.hpp"

#include <dlfcn.h>
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/prctl.h>
#include <sys/signalfd.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <mutex>
#include <thread>
#include <vector>

#include "bauvox/importers/ReaderProcess.hpp"

extern char** environ;

namespace bauvox::importers::reader {

namespace fs = std::filesystem;

std::string signalName(int sig) {
    if (const char* abbrev = ::sigabbrev_np(sig)) return std::string("SIG") + abbrev;
    return "signal " + std::to_string(sig);
}

namespace {

/// The server's socket in the server.
constexpr int kServerSocket = 3;
/// How long bauvox waits for the server's answers (its start, a fork) before giving up on it.
constexpr int kAnswerMilliseconds = 30000;
/// Starts of a server per bauvox process before reads fall back to fork + exec for good.
constexpr int kMaxStarts = 4;

std::string describeStatus(int status) {
    if (WIFSIGNALED(status)) return signalName(WTERMSIG(status));
    if (WIFEXITED(status)) return "exit status " + std::to_string(WEXITSTATUS(status));
    return "wait status " + std::to_string(status);
}

/// Sends one datagram (never SIGPIPE). @returns false when the other end is gone.
bool sendMessage(int socket, char tag, const void* payload = nullptr, std::size_t size = 0) {
    std::vector<char> bytes(1 + size);
    bytes[0] = tag;
    if (size > 0) std::memcpy(bytes.data() + 1, payload, size);
    while (true) {
        const ssize_t sent = ::send(socket, bytes.data(), bytes.size(), MSG_NOSIGNAL);
        if (sent < 0 && errno == EINTR) continue;
        return sent == static_cast<ssize_t>(bytes.size());
    }
}

bool sendText(int socket, char tag, const std::string& text) { return sendMessage(socket, tag, text.data(), text.size()); }

bool sendPid(int socket, char tag, pid_t pid) {
    const std::int64_t value = pid;
    return sendMessage(socket, tag, &value, sizeof value);
}

/// Receives one datagram, waiting at most @p milliseconds (-1: for ever). Empty on end, error or
/// timeout (@p why says which).
std::string receiveMessage(int socket, int milliseconds, std::string& why) {
    pollfd p{socket, POLLIN, 0};
    while (true) {
        const int ready = ::poll(&p, 1, milliseconds);
        if (ready < 0 && errno == EINTR) continue;
        if (ready == 0) {
            why = "no answer in " + std::to_string(milliseconds / 1000) + " s";
            return {};
        }
        if (ready < 0) {
            why = std::strerror(errno);
            return {};
        }
        break;
    }
    std::array<char, 4096> buffer{};
    while (true) {
        const ssize_t got = ::recv(socket, buffer.data(), buffer.size(), 0);
        if (got < 0 && errno == EINTR) continue;
        if (got <= 0) {
            why = got == 0 ? "its socket closed" : std::strerror(errno);
            return {};
        }
        return std::string(buffer.data(), static_cast<std::size_t>(got));
    }
}

std::int64_t payloadInteger(const std::string& message) {
    std::int64_t value = 0;
    if (message.size() >= 1 + sizeof value) std::memcpy(&value, message.data() + 1, sizeof value);
    return value;
}

/// The threads of this process (/proc/self/status), 0 when unknown.
int threadCount() {
    std::ifstream status("/proc/self/status");
    std::string line;
    while (std::getline(status, line)) {
        if (line.rfind("Threads:", 0) == 0) return std::atoi(line.c_str() + 8);
    }
    return 0;
}

// ---------------------------------------------------------------------------------------------
// bauvox's side.

/// The one server of this bauvox process.
struct Server {
    std::mutex mutex;
    pid_t pid = 0;
    int socket = -1;
    bool ready = false;
    /// What the server inherited: executable, working folder and environment. A read whose
    /// differ (a test's MALLOC_PERTURB_, a changed TMPDIR) restarts the server, so that every
    /// child starts from what a fork + exec now would give it.
    std::string key;
    int starts = 0;
    /// Set once the server failed for good: why reads fork + exec.
    std::string disabled;
    int enabled = -1;  // -1: BAUVOX_READER_SERVER decides
    /// The process that started the server: a fork of bauvox (a test's child) inherits this
    /// state but not the server as its child, and starts its own.
    pid_t owner = 0;

    ~Server() {
        if (owner == ::getpid()) drop();
    }

    /// Forgets a server inherited through a fork (its socket is closed, the server left alone).
    void forgetInherited() {
        if (pid > 0 && owner != ::getpid()) {
            ::close(socket);
            pid = 0;
            socket = -1;
            ready = false;
            starts = 0;
        }
    }

    /// Closes the socket, kills and reaps the server. @returns how it ended.
    std::string drop() {
        if (pid <= 0) return {};
        ::close(socket);
        // Our own child, not reaped yet: its pid cannot have been reused.
        ::kill(pid, SIGKILL);
        int status = 0;
        while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
        }
        pid = 0;
        socket = -1;
        ready = false;
        return describeStatus(status);
    }

    /// Spawns `EXE __reader-server PARENT` with its socket at fd 3. @returns why not, or empty.
    std::string start(const fs::path& executable) {
        int pair[2];
        if (::socketpair(AF_UNIX, SOCK_SEQPACKET | SOCK_CLOEXEC, 0, pair) != 0) return std::string("socketpair: ") + std::strerror(errno);
        // Above 3, so that dup2 onto fd 3 always clears close-on-exec.
        const int theirs = ::fcntl(pair[1], F_DUPFD_CLOEXEC, 10);
        ::close(pair[1]);
        if (theirs < 0) {
            ::close(pair[0]);
            return std::string("fcntl: ") + std::strerror(errno);
        }
        posix_spawn_file_actions_t actions;
        posix_spawn_file_actions_init(&actions);
        posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
        posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
        posix_spawn_file_actions_adddup2(&actions, theirs, kServerSocket);
        std::string exe = executable.string();
        std::string command = "__reader-server";
        std::string parent = std::to_string(::getpid());
        char* argv[] = {exe.data(), command.data(), parent.data(), nullptr};
        pid_t spawned = 0;
        const int failed = ::posix_spawn(&spawned, exe.c_str(), &actions, nullptr, argv, environ);
        posix_spawn_file_actions_destroy(&actions);
        ::close(theirs);
        if (failed != 0) {
            ::close(pair[0]);
            return "cannot start " + exe + ": " + std::strerror(failed);
        }
        pid = spawned;
        socket = pair[0];
        ready = false;
        owner = ::getpid();
        ++starts;
        return {};
    }

    /// Waits for the server's 'R'. @returns why it did not come (the server is dropped then), or empty.
    std::string waitReady() {
        std::string why;
        const std::string answer = receiveMessage(socket, kAnswerMilliseconds, why);
        if (!answer.empty() && answer[0] == 'R') {
            ready = true;
            return {};
        }
        if (!answer.empty() && answer[0] == 'X') why = answer.substr(1);
        const std::string ended = drop();
        return why + " (it ended: " + ended + ")";
    }
};

Server& server() {
    static Server s;
    return s;
}

std::string keyFor(const fs::path& executable) {
    std::string key = executable.string();
    key += '\0';
    std::error_code ec;
    key += fs::current_path(ec).string();
    for (char** e = environ; e && *e; ++e) {
        key += '\0';
        key += *e;
    }
    return key;
}

bool enabledLocked(Server& s) {
    if (s.enabled < 0) {
        const char* env = std::getenv("BAUVOX_READER_SERVER");
        s.enabled = env && std::string_view(env) == "0" ? 0 : 1;
    }
    return s.enabled == 1;
}

// ---------------------------------------------------------------------------------------------
// The server's side.

pid_t g_parent = 0;

/// PR_SET_PDEATHSIG fires when the *thread* that started the server ends (a viewer's worker), not
/// only the process: the server ends only when its parent is really gone.
void onParentThreadEnded(int) {
    if (::getppid() != g_parent) ::_exit(0);
}

/// A read in flight: the child's pid -> its socket.
struct Read {
    int socket = -1;
    bool killed = false;
};

/// Forks the child for one read; it never returns in the child.
void forkRead(int readSocket, int in, int out, int err, std::map<pid_t, Read>& reads, int signals, const sigset_t& previousMask) {
    const auto closeReceived = [&] {
        ::close(in);
        ::close(out);
        ::close(err);
    };
    if (const int threads = threadCount(); threads != 1) {
        sendText(readSocket, 'X', "the reader server has " + std::to_string(threads) + " threads; it forks only with one");
        ::close(readSocket);
        closeReceived();
        return;
    }
    const pid_t self = ::getpid();
    const pid_t pid = ::fork();
    if (pid == 0) {
        // The child dies with the server (which dies with bauvox).
        ::prctl(PR_SET_PDEATHSIG, SIGKILL);
        if (::getppid() != self) ::_exit(3);
        ::close(kServerSocket);
        ::close(signals);
        for (const auto& [other, read] : reads) ::close(read.socket);
        ::close(readSocket);
        ::signal(SIGUSR1, SIG_DFL);
        ::sigprocmask(SIG_SETMASK, &previousMask, nullptr);
        if (::dup2(in, STDIN_FILENO) < 0 || ::dup2(out, STDOUT_FILENO) < 0 || ::dup2(err, STDERR_FILENO) < 0) ::_exit(3);
        closeReceived();
        ::_exit(runReaderProcess());
    }
    closeReceived();
    if (pid < 0) {
        sendText(readSocket, 'X', std::string("fork: ") + std::strerror(errno));
        ::close(readSocket);
        return;
    }
    sendPid(readSocket, 'P', pid);
    reads[pid] = Read{readSocket, false};
}

}  // namespace

// --- ServerChild ------------------------------------------------------------------------------

ServerChild::~ServerChild() {
    if (socket_ >= 0) {
        kill();
        reap();
    }
}

void ServerChild::kill() noexcept {
    if (socket_ >= 0) sendMessage(socket_, 'K');
}

std::optional<int> ServerChild::reap() {
    std::optional<int> status;
    while (socket_ >= 0) {
        std::string why;
        const std::string message = receiveMessage(socket_, -1, why);
        if (!message.empty() && message[0] == 'W') status = static_cast<int>(payloadInteger(message));
        if (message.empty() || message[0] == 'W') {
            ::close(socket_);
            socket_ = -1;
        }
    }
    return status;
}

// --- bauvox's side ----------------------------------------------------------------------------

ServerFork forkFromServer(const fs::path& executable, int in, int out, int err) {
    Server& s = server();
    const std::lock_guard lock(s.mutex);
    s.forgetInherited();
    if (!enabledLocked(s)) return {nullptr, 0, "fork + exec per read (the fork server is off: BAUVOX_READER_SERVER=0)"};
    if (!s.disabled.empty()) return {nullptr, 0, "fork + exec per read (" + s.disabled + ")"};
    // A server started early (startServer) that has not answered yet.
    if (s.pid > 0 && !s.ready) {
        if (const std::string why = s.waitReady(); !why.empty()) {
            s.disabled = "the fork server could not start: " + why;
            return {nullptr, 0, "fork + exec per read (" + s.disabled + ")"};
        }
    }
    const std::string key = keyFor(executable);
    std::string restarted;
    if (s.pid > 0 && s.key != key) {
        s.drop();
        restarted = "restarted: the executable, working folder or environment changed";
    }
    std::string failure;
    for (int attempt = 0; attempt < 2; ++attempt) {
        if (s.pid <= 0) {
            if (s.starts >= kMaxStarts) {
                s.disabled = "the fork server failed " + std::to_string(s.starts) + " times";
                return {nullptr, 0, "fork + exec per read (" + s.disabled + ")"};
            }
            std::string why = s.start(executable);
            if (why.empty()) why = s.waitReady();
            if (!why.empty()) {
                s.disabled = "the fork server could not start: " + why;
                return {nullptr, 0, "fork + exec per read (" + s.disabled + ")"};
            }
            s.key = key;
        }
        int pair[2];
        if (::socketpair(AF_UNIX, SOCK_SEQPACKET | SOCK_CLOEXEC, 0, pair) != 0) {
            return {nullptr, 0, std::string("fork + exec for this read (socketpair: ") + std::strerror(errno) + ")"};
        }
        const int fds[4] = {pair[1], in, out, err};
        char tag = 'F';
        iovec iov{&tag, 1};
        alignas(cmsghdr) char control[CMSG_SPACE(sizeof fds)] = {};
        msghdr message{};
        message.msg_iov = &iov;
        message.msg_iovlen = 1;
        message.msg_control = control;
        message.msg_controllen = sizeof control;
        cmsghdr* rights = CMSG_FIRSTHDR(&message);
        rights->cmsg_level = SOL_SOCKET;
        rights->cmsg_type = SCM_RIGHTS;
        rights->cmsg_len = CMSG_LEN(sizeof fds);
        std::memcpy(CMSG_DATA(rights), fds, sizeof fds);
        ssize_t sent = -1;
        do {
            sent = ::sendmsg(s.socket, &message, MSG_NOSIGNAL);
        } while (sent < 0 && errno == EINTR);
        ::close(pair[1]);
        std::string why = sent == 1 ? std::string() : std::string("sending failed: ") + std::strerror(errno);
        if (why.empty()) {
            const std::string answer = receiveMessage(pair[0], kAnswerMilliseconds, why);
            if (!answer.empty() && answer[0] == 'P') {
                std::string how = "fork server";
                if (!restarted.empty()) how += " (" + restarted + ")";
                return {std::make_unique<ServerChild>(pair[0], static_cast<pid_t>(payloadInteger(answer))), s.pid, how};
            }
            if (!answer.empty() && answer[0] == 'X') why = answer.substr(1);
        }
        ::close(pair[0]);
        const pid_t previous = s.pid;
        const std::string ended = s.drop();
        failure = "the previous one (pid " + std::to_string(previous) + ") failed: " + why + "; it ended: " + ended;
        restarted = "restarted: " + failure;
    }
    return {nullptr, 0, "fork + exec for this read (a restarted fork server failed too: " + failure + ")"};
}

void startServer(const fs::path& executable) {
    Server& s = server();
    const std::lock_guard lock(s.mutex);
    s.forgetInherited();
    if (!enabledLocked(s) || !s.disabled.empty() || s.pid > 0 || executable.empty()) return;
    if (const std::string why = s.start(executable); why.empty()) {
        s.key = keyFor(executable);
    } else {
        s.disabled = "the fork server could not start: " + why;
    }
}

pid_t serverPid() {
    Server& s = server();
    const std::lock_guard lock(s.mutex);
    s.forgetInherited();
    return s.pid;
}

bool serverEnabled() {
    Server& s = server();
    const std::lock_guard lock(s.mutex);
    return enabledLocked(s);
}

void setServerEnabled(bool enabled) {
    Server& s = server();
    const std::lock_guard lock(s.mutex);
    s.enabled = enabled ? 1 : 0;
    s.forgetInherited();
    if (!enabled) {
        s.drop();
    } else {
        // A fresh chance for a server that failed.
        s.disabled.clear();
        s.starts = 0;
    }
}

// --- the server's side -------------------------------------------------------------------------

int runServer(pid_t parent) {
    g_parent = parent;
    struct sigaction onDeath {};
    onDeath.sa_handler = &onParentThreadEnded;
    sigemptyset(&onDeath.sa_mask);
    ::sigaction(SIGUSR1, &onDeath, nullptr);
    ::prctl(PR_SET_PDEATHSIG, SIGUSR1);
    if (::getppid() != parent) return 0;
    struct stat socketStat {};
    if (::fstat(kServerSocket, &socketStat) != 0 || !S_ISSOCK(socketStat.st_mode)) {
        std::fputs("bauvox-reader: __reader-server is started by bauvox, with its socket at fd 3\n", stderr);
        return 2;
    }
    ::fcntl(kServerSocket, F_SETFD, FD_CLOEXEC);
    sigset_t childSignal, previousMask;
    sigemptyset(&childSignal);
    sigaddset(&childSignal, SIGCHLD);
    ::sigprocmask(SIG_BLOCK, &childSignal, &previousMask);
    const int signals = ::signalfd(-1, &childSignal, SFD_CLOEXEC | SFD_NONBLOCK);
    if (signals < 0) {
        sendText(kServerSocket, 'X', std::string("signalfd: ") + std::strerror(errno));
        return 4;
    }
    // log4cplus (OpenVDB's logging) starts a pool of 4 threads in its static initializer, for
    // asynchronous appenders nothing in bauvox configures: a reader process has them from its
    // start. Its own shutdown joins them (looked up at run time: log4cplus comes with OpenVDB and
    // has no headers here). A thread that has been joined leaves the count a moment later.
    using Shutdown = void (*)();
    if (const auto shutdown = reinterpret_cast<Shutdown>(::dlsym(RTLD_DEFAULT, "_ZN9log4cplus18shutdownThreadPoolEv"))) shutdown();
    int threads = threadCount();
    for (int wait = 0; threads != 1 && wait < 200; ++wait) {
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
        threads = threadCount();
    }
    if (threads != 1) {
        sendText(kServerSocket, 'X', "the reader server has " + std::to_string(threads) + " threads at its start");
        return 4;
    }
    if (!sendPid(kServerSocket, 'R', ::getpid())) return 0;

    std::map<pid_t, Read> reads;
    std::vector<pollfd> waits;
    std::vector<pid_t> waitingPids;
    while (true) {
        waits = {{kServerSocket, POLLIN, 0}, {signals, POLLIN, 0}};
        waitingPids.clear();
        for (const auto& [pid, read] : reads) {
            if (read.killed) continue;
            waits.push_back({read.socket, POLLIN, 0});
            waitingPids.push_back(pid);
        }
        if (::poll(waits.data(), waits.size(), -1) < 0) {
            if (errno == EINTR) continue;
            break;
        }
        // A kill request or a closed socket: bauvox gave up on the read. The child is still
        // unreaped (reaping below removes it from `reads`), so its pid is still its own.
        for (std::size_t i = 0; i < waitingPids.size(); ++i) {
            if (waits[2 + i].revents == 0) continue;
            Read& read = reads[waitingPids[i]];
            char ignored = 0;
            (void)::recv(read.socket, &ignored, 1, MSG_DONTWAIT);
            ::kill(waitingPids[i], SIGKILL);
            read.killed = true;
        }
        if (waits[1].revents != 0) {
            signalfd_siginfo info{};
            while (::read(signals, &info, sizeof info) == sizeof info) {
            }
            int status = 0;
            pid_t ended = 0;
            while ((ended = ::waitpid(-1, &status, WNOHANG)) > 0) {
                const auto found = reads.find(ended);
                if (found == reads.end()) continue;
                const std::int64_t value = status;
                sendMessage(found->second.socket, 'W', &value, sizeof value);
                ::close(found->second.socket);
                reads.erase(found);
            }
        }
        if (waits[0].revents != 0) {
            char tag = 0;
            iovec iov{&tag, 1};
            alignas(cmsghdr) char control[CMSG_SPACE(4 * sizeof(int))] = {};
            msghdr message{};
            message.msg_iov = &iov;
            message.msg_iovlen = 1;
            message.msg_control = control;
            message.msg_controllen = sizeof control;
            const ssize_t got = ::recvmsg(kServerSocket, &message, MSG_CMSG_CLOEXEC);
            if (got < 0 && errno == EINTR) continue;
            // bauvox closed its end (it ended): the children die with the server.
            if (got <= 0) break;
            std::vector<int> fds;
            for (cmsghdr* c = CMSG_FIRSTHDR(&message); c; c = CMSG_NXTHDR(&message, c)) {
                if (c->cmsg_level != SOL_SOCKET || c->cmsg_type != SCM_RIGHTS) continue;
                const std::size_t n = (c->cmsg_len - CMSG_LEN(0)) / sizeof(int);
                for (std::size_t k = 0; k < n; ++k) {
                    int fd = -1;
                    std::memcpy(&fd, CMSG_DATA(c) + k * sizeof(int), sizeof fd);
                    fds.push_back(fd);
                }
            }
            if (tag == 'F' && fds.size() == 4 && (message.msg_flags & MSG_CTRUNC) == 0) {
                forkRead(fds[0], fds[1], fds[2], fds[3], reads, signals, previousMask);
            } else {
                for (const int fd : fds) ::close(fd);
            }
        }
    }
    // No static destructors (as in the reader process).
    ::_exit(0);
}

}  // namespace bauvox::importers::reader
