#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

extern "C" {
#include <libavformat/avformat.h>
}

#include <nlohmann/json.hpp>

#include "TestSupport.hpp"
#include "bauvox/core/Image.hpp"

using namespace bauvox;
namespace fs = std::filesystem;

namespace {

std::string slurp(const fs::path& file) {
    std::ifstream in(file, std::ios::binary);
    std::ostringstream text;
    text << in.rdbuf();
    return text.str();
}

/// The ventilated-room sample with an animation: the camera outside the room, with the walls
/// towards it hidden, orbiting a quarter turn while the air velocity fades in.
fs::path animatedScene(const test::TempDir& dir, const std::string& length = R"("frames": 6)") {
    EXPECT_EQ(test::runBauvox({"samples", dir.path().string()}).exitCode, 0);
    const fs::path folder = dir / "ventilated-room";
    nlohmann::json scene = nlohmann::json::parse(slurp(folder / "scene.json"));
    scene["model"]["hidden_parts"] = {"Ceiling", "Wall-South", "Wall-West"};
    scene["camera"] = {{"position", {-3.0, -4.0, 5.0}}, {"target", {2.5, 2.0, 1.2}}, {"up", {0, 0, 1}}, {"fov_y_deg", 50},
                       {"near", 0.05}, {"far", 40}};
    scene["animation"] = nlohmann::json::parse("{\"fps\": 12, " + length + R"(,
        "actions": [{"action": "orbit", "start": 0, "end": 0.5, "degrees": 90}],
        "opacity": [{"layer": "air velocity", "keys": [{"at": 0, "value": 0.3}, {"at": 0.4, "value": 1}]}]})");
    const fs::path file = folder / "animated.json";
    std::ofstream(file) << scene.dump(2);
    return file;
}

struct VideoFacts {
    long long frames = 0;
    double duration = 0.0;
    std::string codec;
    int width = 0, height = 0;
    AVRational frameRate{0, 1};
};

/// The video stream's frames (its packets: one per H.264 frame in MP4) and duration, read with
/// libavformat.
VideoFacts probeWithLibavformat(const fs::path& file) {
    VideoFacts facts;
    AVFormatContext* format = nullptr;
    if (avformat_open_input(&format, file.c_str(), nullptr, nullptr) < 0) {
        ADD_FAILURE() << "libavformat cannot open " << file;
        return facts;
    }
    if (avformat_find_stream_info(format, nullptr) >= 0) {
        const int index = av_find_best_stream(format, AVMEDIA_TYPE_VIDEO, -1, -1, nullptr, 0);
        if (index >= 0) {
            const AVStream* stream = format->streams[index];
            facts.codec = avcodec_get_name(stream->codecpar->codec_id);
            facts.width = stream->codecpar->width;
            facts.height = stream->codecpar->height;
            facts.frameRate = stream->avg_frame_rate;
            facts.duration = static_cast<double>(stream->duration) * av_q2d(stream->time_base);
            AVPacket* packet = av_packet_alloc();
            while (av_read_frame(format, packet) >= 0) {
                if (packet->stream_index == index) ++facts.frames;
                av_packet_unref(packet);
            }
            av_packet_free(&packet);
        }
    }
    avformat_close_input(&format);
    return facts;
}

/// ffprobe's view of the first video stream (key=value lines), or empty when ffprobe is absent.
std::map<std::string, std::string> probeWithFfprobe(const fs::path& file) {
    std::map<std::string, std::string> out;
    if (std::system("command -v ffprobe >/dev/null 2>&1") != 0) return out;
    const auto r = test::runProgram("ffprobe", {"-v", "error", "-count_frames", "-select_streams", "v:0", "-show_entries",
                                                "stream=codec_name,width,height,nb_read_frames,duration,r_frame_rate", "-of",
                                                "default=noprint_wrappers=1", file.string()});
    EXPECT_EQ(r.exitCode, 0) << r.err;
    std::istringstream lines(r.out);
    std::string line;
    while (std::getline(lines, line)) {
        const auto eq = line.find('=');
        if (eq != std::string::npos) out[line.substr(0, eq)] = line.substr(eq + 1);
    }
    return out;
}

bool sameBytes(const fs::path& a, const fs::path& b) { return slurp(a) == slurp(b) && !slurp(a).empty(); }

}  // namespace

TEST(AnimateCommand, WritesAnMp4WithTheRightFrameCountAndDuration) {
    test::TempDir dir;
    const fs::path scene = animatedScene(dir);
    const fs::path video = dir / "orbit.mp4";
    const auto r = test::runBauvox({"animate", scene.string(), "-o", video.string(), "--size", "128x96"});
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_NE(r.out.find(video.string()), std::string::npos) << r.out;
    EXPECT_FALSE(fs::exists(dir / "orbit.mp4.partial"));

    const VideoFacts facts = probeWithLibavformat(video);
    EXPECT_EQ(facts.codec, "h264");
    EXPECT_EQ(facts.frames, 6);
    EXPECT_NEAR(facts.duration, 0.5, 1e-9) << "6 frames at 12 frames/s";
    EXPECT_EQ(facts.width, 128);
    EXPECT_EQ(facts.height, 96);
    EXPECT_EQ(facts.frameRate.num * 1, 12 * facts.frameRate.den);

    const auto probe = probeWithFfprobe(video);
    if (probe.empty()) {
        std::printf("ffprobe not installed: checked with libavformat only (scripts/install-deps.sh installs ffmpeg)\n");
    } else {
        EXPECT_EQ(probe.at("codec_name"), "h264");
        EXPECT_EQ(probe.at("nb_read_frames"), "6");
        EXPECT_NEAR(std::stod(probe.at("duration")), 0.5, 1e-6);
        EXPECT_EQ(probe.at("r_frame_rate"), "12/1");
    }

    // --fps with a duration keeps the duration: 0.5 s at 24 frames/s is 12 frames.
    const fs::path byDuration = animatedScene(dir, R"("duration": 0.5)");
    const fs::path faster = dir / "faster.mp4";
    ASSERT_EQ(test::runBauvox({"animate", byDuration.string(), "-o", faster.string(), "--size", "32x24", "--fps", "24"}).exitCode, 0);
    const VideoFacts fast = probeWithLibavformat(faster);
    EXPECT_EQ(fast.frames, 12);
    EXPECT_NEAR(fast.duration, 0.5, 1e-9);
    // --frames: a part of the video.
    const fs::path part = dir / "part.mp4";
    ASSERT_EQ(test::runBauvox({"animate", scene.string(), "-o", part.string(), "--size", "32x24", "--frames", "2:4"}).exitCode, 0);
    EXPECT_EQ(probeWithLibavformat(part).frames, 3);
    EXPECT_NEAR(probeWithLibavformat(part).duration, 0.25, 1e-9);
}

TEST(AnimateCommand, PngFramesAreWhatRenderDrawsForThatFramesScene) {
    test::TempDir dir;
    const fs::path scene = animatedScene(dir);
    const auto r = test::runBauvox({"animate", scene.string(), "-o", (dir / "f_%03d.png").string(), "--size", "80x60"});
    ASSERT_EQ(r.exitCode, 0) << r.err;
    for (int f = 0; f < 6; ++f) EXPECT_TRUE(fs::exists(dir / ("f_00" + std::to_string(f) + ".png"))) << f;
    EXPECT_FALSE(fs::exists(dir / "f_006.png"));

    // Frame 0: the orbit has not turned and the air's opacity factor is 0.3.
    nlohmann::json first = nlohmann::json::parse(slurp(scene));
    first.erase("animation");
    for (auto& knot : first["volumes"][0]["transfer_function"]["opacity"]) knot[1] = knot[1].get<double>() * 0.3;
    const fs::path firstScene = dir / "ventilated-room" / "frame0.json";
    std::ofstream(firstScene) << first.dump(2);
    ASSERT_EQ(test::runBauvox({"render", firstScene.string(), "-o", (dir / "render0.png").string(), "--size", "80x60"}).exitCode, 0);
    const Image rendered = readPng(dir / "render0.png");
    const Image animated = readPng(dir / "f_000.png");
    EXPECT_EQ(test::compareImages(rendered, animated).maxAbs, 0) << "frame 0 is bauvox render of that frame's scene";
    EXPECT_GT(test::distinctColours(animated), 200u);

    // The orbit moves the picture: the last frame is a quarter turn away.
    EXPECT_GT(test::compareImages(animated, readPng(dir / "f_005.png")).meanAbs, 5.0);

    // A batch job's share writes the same files as the whole run.
    test::TempDir part;
    ASSERT_EQ(test::runBauvox({"animate", scene.string(), "-o", (part / "f_%03d.png").string(), "--size", "80x60", "--frames", "4:"}).exitCode, 0);
    EXPECT_FALSE(fs::exists(part / "f_003.png"));
    EXPECT_TRUE(sameBytes(part / "f_004.png", dir / "f_004.png"));
    EXPECT_TRUE(sameBytes(part / "f_005.png", dir / "f_005.png"));
}

TEST(AnimateCommand, BadArgumentsGiveClearErrors) {
    test::TempDir dir;
    const fs::path scene = animatedScene(dir);
    const auto run = [&](std::vector<std::string> extra) {
        std::vector<std::string> args{"animate", scene.string()};
        args.insert(args.end(), extra.begin(), extra.end());
        return test::runBauvox(args);
    };
    const auto expectError = [&](std::vector<std::string> extra, int code, const std::string& text) {
        const auto r = run(extra);
        EXPECT_EQ(r.exitCode, code) << r.err;
        EXPECT_NE(r.err.find(text), std::string::npos) << "wanted \"" << text << "\" in: " << r.err;
    };
    const std::string mp4 = (dir / "x.mp4").string();
    expectError({}, 2, "missing -o OUT.mp4 or -o OUT_%04d.png");
    expectError({"-o", (dir / "x.gif").string()}, 2, "write OUT.mp4 (a video) or OUT_%04d.png");
    expectError({"-o", (dir / "x.png").string()}, 2, "a PNG sequence needs the frame number in the name");
    expectError({"-o", (dir / "x_%s.png").string()}, 2, "only %d or %0Nd may follow %");
    expectError({"-o", (dir / "x_%d_%d.png").string()}, 2, "more than one %");
    expectError({"-o", mp4, "--frames", "3"}, 2, "--frames wants A:B");
    expectError({"-o", mp4, "--frames", "4:2"}, 2, "the first frame is after the last");
    expectError({"-o", mp4, "--frames", "0:6"}, 2, "the animation has 6 frames (0..5)");
    expectError({"-o", mp4, "--frames", "a:2"}, 2, "a is not a frame number");
    expectError({"-o", mp4, "--fps", "0"}, 2, "--fps wants a whole number of frames per second in 1..240, got 0");
    expectError({"-o", mp4, "--fps", "2.5"}, 2, "--fps wants a whole number");
    expectError({"-o", mp4, "--size", "65x48"}, 2, "an MP4 (H.264, 4:2:0) needs an even width and height, got 65 x 48");
    EXPECT_FALSE(fs::exists(mp4));

    const fs::path byDuration = animatedScene(dir, R"("duration": 0.5)");
    const auto odd = test::runBauvox({"animate", byDuration.string(), "-o", mp4, "--fps", "25"});
    EXPECT_EQ(odd.exitCode, 2);
    EXPECT_NE(odd.err.find("is 12.5 frames"), std::string::npos) << odd.err;

    const fs::path still = dir / "ventilated-room" / "scene.json";
    const auto none = test::runBauvox({"animate", still.string(), "-o", mp4});
    EXPECT_EQ(none.exitCode, 1);
    EXPECT_NE(none.err.find(still.string() + ": has no \"animation\" object"), std::string::npos) << none.err;

    const auto unwritable = run({"-o", (dir / "missing-folder" / "x.mp4").string(), "--size", "32x24"});
    EXPECT_EQ(unwritable.exitCode, 1);
    EXPECT_NE(unwritable.err.find("bauvox: error: " + (dir / "missing-folder" / "x.mp4").string() + ": cannot write"), std::string::npos)
        << unwritable.err;
}

TEST(AnimateCommand, MpiRanksWriteTheSameBytesAsOneProcess) {
    if (std::system("command -v mpirun >/dev/null 2>&1") != 0) GTEST_SKIP() << "mpirun not installed (Open MPI: libopenmpi-dev)";
    const auto help = test::runBauvox({"animate", "--help"});
    if (help.out.find("MPI: built in") == std::string::npos) GTEST_SKIP() << "this bauvox was built without MPI";
    // Open MPI refuses to start as root without these; harmless otherwise.
    setenv("OMPI_ALLOW_RUN_AS_ROOT", "1", 1);
    setenv("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1", 1);
    test::TempDir dir;
    const fs::path scene = animatedScene(dir, R"("frames": 5)");
    // 128 x 96: at 64 x 48 (4 x 3 macroblocks) libx264 164 gave different streams from one run to
    // the next on the very same frames, MPI or not (docs/animation.md).
    const auto mpi = [&](const std::string& output) {
        return test::runProgram("mpirun", {"-n", "2", "--oversubscribe", BAUVOX_BINARY, "animate", scene.string(), "-o", output, "--size", "128x96"});
    };
    ASSERT_EQ(test::runBauvox({"animate", scene.string(), "-o", (dir / "one.mp4").string(), "--size", "128x96"}).exitCode, 0);
    const auto video = mpi((dir / "two.mp4").string());
    ASSERT_EQ(video.exitCode, 0) << video.err;
    EXPECT_NE(video.err.find("on 2 processes"), std::string::npos) << "really split over two ranks: " << video.err;
    EXPECT_TRUE(sameBytes(dir / "one.mp4", dir / "two.mp4")) << "the MPI video differs from the single-process one";

    test::TempDir one, two;
    ASSERT_EQ(test::runBauvox({"animate", scene.string(), "-o", (one / "f_%d.png").string(), "--size", "128x96"}).exitCode, 0);
    const auto pngs = mpi((two / "f_%d.png").string());
    ASSERT_EQ(pngs.exitCode, 0) << pngs.err;
    for (int f = 0; f < 5; ++f) EXPECT_TRUE(sameBytes(one / ("f_" + std::to_string(f) + ".png"), two / ("f_" + std::to_string(f) + ".png"))) << f;

    // A bad argument stops every rank with one clear message, not a hang.
    const auto bad = test::runProgram("mpirun", {"-n", "2", "--oversubscribe", BAUVOX_BINARY, "animate", scene.string(), "-o", (dir / "x.mp4").string(), "--frames", "9:9"});
    EXPECT_NE(bad.exitCode, 0);
    EXPECT_NE(bad.err.find("the animation has 5 frames"), std::string::npos) << bad.err;
}
