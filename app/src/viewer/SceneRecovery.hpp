#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "bauvox/core/Scene.hpp"

namespace bauvox::app {

/// Crash recovery for one viewer window: while its scene has unsaved changes, the window writes
/// the scene here every minute and before every import (save()); a save, a clean close or a
/// scene without changes removes it again (discard()).
///
/// Each window owns a session in the recovery folder: `<id>.json` (the scene and the file it came
/// from) and `<id>.lock`, which the window holds locked (flock) while it lives. The kernel frees
/// that lock however the process ends, so a recovery file whose lock can be taken belongs to a
/// viewer that died without closing: orphans() lists those, and the next start offers them. Two
/// viewers running at once never see each other's sessions as orphans.
class SceneRecovery {
public:
    /// A recovery file left by a viewer that ended without closing its scene.
    struct Orphan {
        std::filesystem::path recoveryFile;
        /// The scene file the autosaved scene came from; empty for a scene never saved.
        std::filesystem::path sceneFile;
        std::string sceneName;
        /// When it was autosaved, local time ("2026-12-15 14:03").
        std::string savedAt;
        std::size_t layers = 0;
    };

    /// Starts a session in @p folder (created if missing).
    /// @throws FileError when the folder or the lock file cannot be made.
    explicit SceneRecovery(std::filesystem::path folder);
    /// Removes this session's files: the process ends normally.
    ~SceneRecovery();
    SceneRecovery(const SceneRecovery&) = delete;
    SceneRecovery& operator=(const SceneRecovery&) = delete;

    /// `$BAUVOX_RECOVERY_DIR`, else `bauvox/recovery` in the user's config folder (~/.config).
    static std::filesystem::path defaultFolder();

    const std::filesystem::path& folder() const noexcept { return folder_; }
    /// This session's recovery file (it exists only after save()).
    const std::filesystem::path& file() const noexcept { return file_; }

    /// Writes @p scene (read from @p sceneFile, empty for a new scene) atomically; the paths it
    /// names are written absolute, so it reads back from the recovery folder unchanged.
    /// @throws FileError.
    void save(const Scene& scene, const std::filesystem::path& sceneFile);
    /// Removes this session's recovery file (nothing to recover any more).
    void discard() noexcept;

    /// Recovery files of viewers that ended without closing, newest first. Unreadable ones are
    /// skipped (and left alone).
    std::vector<Orphan> orphans() const;
    /// The scene of @p orphan. @throws FileError naming the recovery file.
    static Scene read(const Orphan& orphan);
    /// Removes @p orphan's files (restored into this session, or declined).
    static void forget(const Orphan& orphan) noexcept;

private:
    std::filesystem::path folder_;
    std::filesystem::path file_;
    std::filesystem::path lockFile_;
    int lockDescriptor_ = -1;
};

}  // namespace bauvox::app
