#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>

#include "facemap/core/error.hpp"
#include "facemap/io/files.hpp"
#include "facemap/training/checkpoint.hpp"
#include "facemap/training/test_functions.hpp"

namespace fm::training {
namespace {

std::filesystem::path scratch(const std::string& name) {
    const auto dir = std::filesystem::temp_directory_path() / "facemap-test-training";
    std::filesystem::create_directories(dir);
    return dir / name;
}

TrainingOptions smallOptions() {
    TrainingOptions options;
    options.particles = 9;
    options.swarms = 4;
    options.iterations = 15;
    options.seed = 12345678901234ULL;
    return options;
}

TEST(Checkpoint, DoublesRoundTripBitForBit) {
    const std::vector<double> values{0.1 + 0.2,
                                     -0.0,
                                     std::numeric_limits<double>::denorm_min(),
                                     std::numeric_limits<double>::max(),
                                     1.0 / 3.0,
                                     -8.246211251235321,
                                     std::numeric_limits<double>::infinity(),
                                     -std::numeric_limits<double>::infinity()};
    for (double value : values) {
        const nlohmann::json written = nlohmann::json::parse(exactNumber(value).dump());
        const double back = exactNumber(io::JsonReader(written, "test"));
        EXPECT_EQ(std::memcmp(&value, &back, sizeof value), 0) << value;
    }
}

TEST(Checkpoint, SavedStateLoadsIdentically) {
    const ThesisTestFunction objective;
    TrainingOptions options = smallOptions();
    options.targetFitness = -2.5;
    options.variant = PsoVariant::Original;
    SwarmTrainer trainer(objective, options);
    trainer.setIterationLimit(4);
    trainer.run();
    const auto path = scratch("roundtrip.json");
    Checkpoint saved{trainer.state(), {{"source", "candide3"}, {"region", "mouth"}}};
    saveCheckpoint(path, saved);
    const Checkpoint loaded = loadCheckpoint(path);
    EXPECT_EQ(loaded.problem, saved.problem);
    EXPECT_EQ(loaded.state.options.seed, options.seed);
    EXPECT_EQ(loaded.state.options.variant, PsoVariant::Original);
    EXPECT_EQ(loaded.state.options.targetFitness, -2.5);
    // Writing the loaded state again gives the same bytes: nothing was rounded.
    EXPECT_EQ(checkpointToJson(loaded).dump(), checkpointToJson(saved).dump());
    EXPECT_EQ(historyCsv(loaded.state), historyCsv(saved.state));
}

TEST(Checkpoint, ResumingAnInterruptedRunEqualsTheUninterruptedRun) {
    const ThesisTestFunction objective;
    SwarmTrainer uninterrupted(objective, smallOptions());
    uninterrupted.run();

    const auto path = scratch("interrupted.json");
    {
        SwarmTrainer first(objective, smallOptions());
        const StopReason reason = first.run(
            [&](const TrainingState& state) {
                saveCheckpoint(path, {state, {}});
            },
            [](double fraction, std::string_view) { return fraction < 0.4; });
        ASSERT_EQ(reason, StopReason::Cancelled);
        ASSERT_EQ(first.state().iteration, 6);
    }
    SwarmTrainer resumed(objective, loadCheckpoint(path).state);
    resumed.setThreads(2);
    EXPECT_EQ(resumed.run([&](const TrainingState& state) {
        saveCheckpoint(path, {state, {}});
    }),
              StopReason::IterationLimit);
    EXPECT_EQ(historyCsv(resumed.state()), historyCsv(uninterrupted.state()));
    EXPECT_EQ(checkpointToJson({resumed.state(), {}}).dump(),
              checkpointToJson({uninterrupted.state(), {}}).dump());
    EXPECT_EQ(loadCheckpoint(path).state.iteration, 15);
}

TEST(Checkpoint, RefusesAStateOfAnotherObjective) {
    const ThesisTestFunction objective;
    SwarmTrainer trainer(objective, smallOptions());
    trainer.setIterationLimit(1);
    trainer.run();
    const ThesisTestFunction wider(2.0);
    EXPECT_THROW(SwarmTrainer(wider, trainer.state()), Error);
}

TEST(Checkpoint, BadFieldsAreNamedByTheirPointer) {
    const ThesisTestFunction objective;
    SwarmTrainer trainer(objective, smallOptions());
    trainer.setIterationLimit(2);
    trainer.run();
    const nlohmann::json good = checkpointToJson({trainer.state(), {}});
    const auto expectField = [](nlohmann::json body, const std::string& field) {
        try {
            (void)checkpointFromJson(body, "run/checkpoint.json");
            ADD_FAILURE() << "accepted a checkpoint with a bad " << field;
        } catch (const Error& error) {
            EXPECT_EQ(error.where().file, "run/checkpoint.json");
            EXPECT_EQ(error.where().field, field);
        }
    };
    nlohmann::json body = good;
    body["swarms"][1]["particles"][3]["velocity"].erase(0);
    expectField(body, "/swarms/1/particles/3/velocity");
    body = good;
    body["swarms"][0]["particles"][0]["random"][2] = "xyz";
    expectField(body, "/swarms/0/particles/0/random/2");
    body = good;
    body["options"]["variant"] = "fancy";
    expectField(body, "/options/variant");
    body = good;
    body["options"]["particles"] = -3;
    expectField(body, "/options/particles");
    body = good;
    body["iteration"] = 5;
    expectField(body, "/iteration");
    body = good;
    body.erase("history");
    expectField(body, "/history");
}

TEST(Checkpoint, RefusesANewerVersion) {
    const auto path = scratch("newer.json");
    io::writeFileAtomically(path, R"({"format": "facemap.training-checkpoint", "version": 99})");
    try {
        (void)loadCheckpoint(path);
        FAIL();
    } catch (const Error& error) {
        EXPECT_EQ(error.where().field, "/version");
    }
}

}  // namespace
}  // namespace fm::training
