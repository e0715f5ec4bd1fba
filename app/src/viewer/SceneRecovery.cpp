#include "viewer/SceneRecovery.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <fstream>

#include <QStandardPaths>

#include "bauvox/core/AtomicFile.hpp"
#include "bauvox/core/Error.hpp"
#include "bauvox/core/SceneJson.hpp"

namespace bauvox::app {

namespace fs = std::filesystem;

namespace {

// A session's files: `<id>.json` is an ordinary bauvox scene with absolute paths (`bauvox view`
// opens it too), `<id>.origin` the scene file it came from (one line, absent for a new scene),
// `<id>.lock` held with flock while the session lives.
constexpr const char* kSceneSuffix = ".json";
constexpr const char* kOriginSuffix = ".origin";
constexpr const char* kLockSuffix = ".lock";

fs::path withSuffix(const fs::path& lock, const char* suffix) {
    fs::path p = lock;
    p.replace_extension(suffix);
    return p;
}

/// True if @p lock is held by a living process (we cannot take it).
bool isHeld(const fs::path& lock) {
    const int fd = ::open(lock.c_str(), O_RDWR | O_CLOEXEC);
    if (fd < 0) return false;
    const bool held = ::flock(fd, LOCK_EX | LOCK_NB) != 0 && errno == EWOULDBLOCK;
    ::close(fd);  // also releases the lock if we took it
    return held;
}

std::string localTime(fs::file_time_type t) {
    const std::time_t seconds = std::chrono::system_clock::to_time_t(std::chrono::file_clock::to_sys(t));
    std::tm local{};
    ::localtime_r(&seconds, &local);
    char text[32];
    std::strftime(text, sizeof text, "%Y-%m-%d %H:%M", &local);
    return text;
}

/// A session name no other viewer uses: the process id, the start time and a count of the sessions
/// this process opened (two opened within one millisecond would otherwise share a name, and the
/// second could not take the first one's lock).
std::string sessionName() {
    static std::atomic<unsigned> opened{0};
    const auto ms = std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::system_clock::now().time_since_epoch()).count();
    std::string name = "session-";
    name.append(std::to_string(::getpid())).append("-").append(std::to_string(ms));
    name.append("-").append(std::to_string(opened.fetch_add(1)));
    return name;
}

}  // namespace

SceneRecovery::SceneRecovery(fs::path folder) : folder_(std::move(folder)) {
    std::error_code ec;
    fs::create_directories(folder_, ec);
    if (ec) throw FileError(folder_, "cannot create the recovery folder: " + ec.message());
    lockFile_ = folder_ / (sessionName() + kLockSuffix);
    file_ = withSuffix(lockFile_, kSceneSuffix);
    lockDescriptor_ = ::open(lockFile_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0600);
    if (lockDescriptor_ < 0) throw FileError(lockFile_, std::string("cannot create the recovery lock: ") + std::strerror(errno));
    if (::flock(lockDescriptor_, LOCK_EX | LOCK_NB) != 0) {
        const int error = errno;
        ::close(lockDescriptor_);
        throw FileError(lockFile_, std::string("cannot lock the recovery session: ") + std::strerror(error));
    }
}

SceneRecovery::~SceneRecovery() {
    discard();
    std::error_code ec;
    fs::remove(lockFile_, ec);
    ::close(lockDescriptor_);
}

fs::path SceneRecovery::defaultFolder() {
    if (const char* dir = std::getenv("BAUVOX_RECOVERY_DIR"); dir && *dir) return dir;
    const QString config = QStandardPaths::writableLocation(QStandardPaths::GenericConfigLocation);
    return fs::path(config.toStdString()) / "bauvox" / "recovery";
}

void SceneRecovery::save(const Scene& scene, const fs::path& sceneFile) {
    // Empty base directory: every path is written as it is held, absolute.
    const std::string text = sceneToJson(scene, {});
    writeFileAtomically(file_, [&](std::ostream& out) { out << text; });
    const fs::path origin = withSuffix(lockFile_, kOriginSuffix);
    if (sceneFile.empty()) {
        std::error_code ec;
        fs::remove(origin, ec);
    } else {
        writeFileAtomically(origin, [&](std::ostream& out) { out << fs::absolute(sceneFile).string() << '\n'; });
    }
}

void SceneRecovery::discard() noexcept {
    std::error_code ec;
    fs::remove(file_, ec);
    fs::remove(withSuffix(lockFile_, kOriginSuffix), ec);
}

std::vector<SceneRecovery::Orphan> SceneRecovery::orphans() const {
    std::vector<std::pair<fs::file_time_type, Orphan>> found;
    std::error_code ec;
    for (const fs::directory_entry& entry : fs::directory_iterator(folder_, ec)) {
        const fs::path& lock = entry.path();
        if (lock.extension() != kLockSuffix || lock == lockFile_ || isHeld(lock)) continue;
        Orphan orphan;
        orphan.recoveryFile = withSuffix(lock, kSceneSuffix);
        std::error_code timeError;
        const fs::file_time_type saved = fs::last_write_time(orphan.recoveryFile, timeError);
        if (timeError) {
            // A session that ended with nothing to recover: only its lock is left.
            fs::remove(lock, timeError);
            continue;
        }
        orphan.savedAt = localTime(saved);
        if (std::ifstream origin(withSuffix(lock, kOriginSuffix)); origin) {
            std::string line;
            std::getline(origin, line);
            orphan.sceneFile = line;
        }
        try {
            const Scene scene = read(orphan);
            orphan.sceneName = scene.name;
            orphan.layers = scene.volumes.size();
        } catch (const Error&) {
            continue;  // damaged: not offered, left for the user to look at
        }
        found.emplace_back(saved, std::move(orphan));
    }
    std::sort(found.begin(), found.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
    std::vector<Orphan> result;
    for (auto& f : found) result.push_back(std::move(f.second));
    return result;
}

Scene SceneRecovery::read(const Orphan& orphan) { return readSceneFile(orphan.recoveryFile); }

void SceneRecovery::forget(const Orphan& orphan) noexcept {
    std::error_code ec;
    fs::remove(orphan.recoveryFile, ec);
    fs::remove(withSuffix(orphan.recoveryFile, kOriginSuffix), ec);
    fs::remove(withSuffix(orphan.recoveryFile, kLockSuffix), ec);
}

}  // namespace bauvox::app
