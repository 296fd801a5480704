// facemap train SOURCE TARGET --region R [--pso constrained|original] [--particles N]
//   [--iterations N] [--swarms N] [--seed N] [--target-fitness F] [--threads N] -o RUN_DIR
// facemap train --resume RUN_DIR [--iterations N] [--threads N]

#include <cstring>
#include <iostream>
#include <optional>

#include "cli_context.hpp"
#include "facemap/core/error.hpp"
#include "facemap/training/mapping_objective.hpp"
#include "training_support.hpp"

namespace fm::cli {

namespace {

struct TrainArguments {
    std::string source;
    std::string target;
    std::string region;
    std::string variant = "constrained";
    int particles = 50;
    int iterations = 100;
    int swarms = 10;
    std::uint64_t seed = 1;
    std::optional<double> targetFitness;
    int threads = 0;
    std::string output;
    std::string resume;
};

// Runs a new training (no `saved`) or continues `saved`, writing the run directory.
void train(CliContext& context, const RunDirectory& run, const std::string& source,
           const std::string& target, const std::string& region,
           std::optional<training::Checkpoint> saved, const training::TrainingOptions& options,
           std::optional<int> iterations, int threads) {
    const bool resuming = saved.has_value();
    const MappingPair pair = loadMappingPair(context, source, target);
    const fec::MappingOptions mappingOptions;
    const fec::RegionProblem mapping = makeRegionProblem(pair, region, mappingOptions);
    const training::RegionMappingObjective objective(mapping);
    const nlohmann::json problem = problemDescription(pair, region, mappingOptions);

    std::optional<training::SwarmTrainer> trainer;
    if (resuming) {
        if (saved->problem != problem) {
            throw Error::atField(run.checkpoint().string(), "/problem",
                                 "the run was made with other faces or mapping options than "
                                 "this build loads");
        }
        trainer.emplace(objective, std::move(saved->state));
        // The saved bests must come out bit for bit, or continuing would not be the same run.
        if (const int s = trainer->state().bestSwarm(); s >= 0) {
            const training::Swarm& swarm = trainer->state().swarms[static_cast<std::size_t>(s)];
            auto workspace = objective.makeWorkspace();
            const double again = objective.evaluate(swarm.bestPosition, *workspace);
            if (std::memcmp(&again, &swarm.bestFitness, sizeof again) != 0) {
                throw Error::inFile(run.checkpoint().string(),
                                    "re-evaluating the saved best gives " +
                                        training::formatExact(again) + " instead of " +
                                        training::formatExact(swarm.bestFitness) +
                                        ": the faces or the mapping engine changed");
            }
        }
        if (iterations) {
            if (*iterations < trainer->state().iteration) {
                throw Error("the run has already done " +
                            std::to_string(trainer->state().iteration) +
                            " iterations; --iterations must not be smaller");
            }
            trainer->setIterationLimit(*iterations);
        }
    } else {
        trainer.emplace(objective, options);
    }
    trainer->setThreads(threads);

    const auto& state = trainer->state();
    std::cout << (resuming ? "resuming " : "training ") << region << ": " << pair.source.model->name
              << " -> " << pair.target.model->name << ", " << mapping.source().expressions.size()
              << " -> " << mapping.target().expressions.size() << " expressions, "
              << state.options.swarms << " swarms x " << state.options.particles << " particles, "
              << training::toString(state.options.variant) << " PSO, "
              << (resuming ? "from iteration " + std::to_string(state.iteration) + " " : "")
              << "to iteration " << state.options.iterations << "\n"
              << std::flush;

    TrainingProgress progress("train " + region);
    installInterruptHandler();
    const training::StopReason reason = trainer->run(
        [&](const training::TrainingState& current) {
            writeIterationFiles(run, {current, problem});
            progress.update(current);
        },
        [](double, std::string_view) { return !interruptRequested(); });
    progress.finish();
    if (reason == training::StopReason::Cancelled) {
        std::cerr << "facemap: stopped after iteration " << state.iteration
                  << "; continue with: facemap train --resume " << run.root.string() << "\n";
        throw Cancelled{};
    }
    writeFinalFiles(run, pair, state, problem, mapping, mappingOptions, reason);
    const training::Swarm& best = state.swarms[static_cast<std::size_t>(state.bestSwarm())];
    std::cout << "stopped: " << training::toString(reason) << " after " << state.iteration
              << " iterations (" << state.history.back().mappingRunsTotal
              << " mapping runs); best fitness " << training::formatExact(best.bestFitness)
              << ", median " << training::formatExact(state.history.back().median) << "\n"
              << "wrote " << run.best().string() << ", " << run.table().string() << " (.csv), "
              << run.result().string() << ", " << run.history().string() << ", "
              << run.checkpoint().string() << "\n";
}

}  // namespace

void addTrainCommand(CLI::App& app, CliContext& context) {
    auto* command = app.add_subcommand(
        "train", "Train the mapping of one region with particle swarms (thesis 3.9)");
    auto args = std::make_shared<TrainArguments>();
    command->add_option("SOURCE", args->source, "Source face: shipped name or file");
    command->add_option("TARGET", args->target, "Target face: shipped name or file");
    command->add_option("--region", args->region, "Region to map (mouth, jaw, left_eyebrow, ...)");
    command->add_option("--pso", args->variant, "PSO variant")
        ->check(CLI::IsMember({"constrained", "original"}))
        ->capture_default_str();
    command->add_option("--particles", args->particles, "Particles per swarm")
        ->check(CLI::PositiveNumber)
        ->capture_default_str();
    command
        ->add_option("--iterations", args->iterations,
                     "Iteration limit (with --resume: continue up to this many)")
        ->check(CLI::PositiveNumber)
        ->capture_default_str();
    command->add_option("--swarms", args->swarms, "Independent swarms")
        ->check(CLI::PositiveNumber)
        ->capture_default_str();
    command->add_option("--seed", args->seed, "Random seed")->capture_default_str();
    command->add_option("--target-fitness", args->targetFitness,
                        "Stop when the median of the swarm bests is at or below this");
    command->add_option("--threads", args->threads, "Worker threads (0: every core)")
        ->check(CLI::NonNegativeNumber)
        ->capture_default_str();
    command->add_option("-o,--output", args->output, "Run directory to create");
    command->add_option("--resume", args->resume, "Continue the run in this directory");
    command->callback([&context, args, command] {
        const bool iterationsGiven = command->count("--iterations") > 0;
        if (!args->resume.empty()) {
            if (!args->source.empty() || !args->output.empty() || !args->region.empty()) {
                throw CLI::ValidationError("--resume",
                                           "takes only --iterations and --threads besides");
            }
        } else if (args->source.empty() || args->target.empty() || args->region.empty() ||
                   args->output.empty()) {
            throw CLI::ValidationError("train",
                                       "needs SOURCE TARGET --region R -o RUN_DIR, or --resume "
                                       "RUN_DIR");
        }
        context.run([&] {
            if (!args->resume.empty()) {
                const RunDirectory run{args->resume};
                training::Checkpoint saved = training::loadCheckpoint(run.checkpoint());
                const io::JsonReader problem(saved.problem, run.checkpoint().string(), "/problem");
                const std::string source = problem.at("source").string();
                const std::string target = problem.at("target").string();
                const std::string region = problem.at("region").string();
                const training::TrainingOptions options = saved.state.options;
                train(context, run, source, target, region, std::move(saved), options,
                      iterationsGiven ? std::optional<int>(args->iterations) : std::nullopt,
                      args->threads);
                return;
            }
            const RunDirectory run{args->output};
            if (std::filesystem::exists(run.checkpoint())) {
                throw Error::inFile(run.checkpoint().string(),
                                    "already holds a run; continue it with --resume " +
                                        run.root.string() + " or choose another directory");
            }
            training::TrainingOptions options;
            options.variant = training::parsePsoVariant(args->variant);
            options.particles = args->particles;
            options.swarms = args->swarms;
            options.iterations = args->iterations;
            options.seed = args->seed;
            options.targetFitness = args->targetFitness;
            options.validate();
            std::filesystem::create_directories(run.root);
            train(context, run, args->source, args->target, args->region, std::nullopt, options,
                  std::nullopt, args->threads);
        });
    });
}

}  // namespace fm::cli
