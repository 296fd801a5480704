// facemap experiment table5|fig30|fig31|fig26|table6|eq16 -o OUT_DIR [--quick]
//   [--threads N] [--seed N] [--source FACE] [--target FACE]
// The experiments of thesis chapter 4 as ALGORITHM.md §8 fixes them, on our faces
// (default CANDIDE-3 -> Waters): CSV, a Markdown summary with the thesis's columns, and PNG
// charts (GUI builds, through FaceMap::report).

#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <iomanip>
#include <iostream>
#include <map>
#include <numeric>
#include <optional>
#include <sstream>
#include <thread>

#include "cli_context.hpp"
#include "facemap/core/error.hpp"
#include "facemap/fec/mapping_table_io.hpp"
#include "facemap/io/files.hpp"
#include "facemap/training/mapping_objective.hpp"
#include "facemap/training/test_functions.hpp"
#include "training_support.hpp"
#ifdef FACEMAP_HAVE_REPORT
#include "facemap/report/plots.hpp"
#endif
#ifdef FACEMAP_HAVE_RENDER
#include "facemap/render/offscreen.hpp"
#endif

namespace fm::cli {

namespace {

using training::PsoVariant;
using training::TrainingOptions;
using training::TrainingState;
using Clock = std::chrono::steady_clock;

struct ExperimentSettings {
    std::string name;
    std::filesystem::path output;
    bool quick = false;
    int threads = 0;
    std::uint64_t seed = 1;
    std::string source = "candide3";
    std::string target = "waters";
};

struct SwarmRun {
    std::string label;
    TrainingState state;
    training::StopReason reason = training::StopReason::IterationLimit;
    double seconds = 0.0;
};

// Everything an experiment writes; the Markdown is assembled as it goes.
class Experiment {
  public:
    Experiment(CliContext& context, ExperimentSettings settings)
        : context_(context),
          settings_(std::move(settings)),
          start_(Clock::now()),
          startCpu_(processCpuSeconds()) {
        double load[1] = {0.0};
        startLoad_ = getloadavg(load, 1) == 1 ? load[0] : -1.0;
        std::filesystem::create_directories(settings_.output);
    }

    const ExperimentSettings& settings() const { return settings_; }
    bool quick() const { return settings_.quick; }

    const MappingPair& faces() {
        if (!pair_) {
            pair_ = loadMappingPair(context_, settings_.source, settings_.target);
        }
        return *pair_;
    }
    const fec::RegionProblem& region(const std::string& name) {
        auto found = problems_.find(name);
        if (found == problems_.end()) {
            found = problems_.emplace(name, makeRegionProblem(faces(), name)).first;
        }
        return found->second;
    }
    std::string facesLabel() {
        return faces().source.model->name + " -> " + faces().target.model->name;
    }

    SwarmRun train(const training::Objective& objective, const TrainingOptions& options,
                   const std::string& label, const training::IterationObserver& observer = {}) {
        const auto begin = Clock::now();
        training::SwarmTrainer trainer(objective, options);
        trainer.setThreads(settings_.threads);
        TrainingProgress progress(settings_.name + " " + label, std::chrono::seconds(2));
        installInterruptHandler();
        const training::StopReason reason = trainer.run(
            [&](const TrainingState& state) {
                if (observer) {
                    observer(state);
                }
                progress.update(state);
            },
            [](double, std::string_view) { return !interruptRequested(); });
        progress.finish();
        if (reason == training::StopReason::Cancelled) {
            throw Cancelled{};
        }
        const double seconds = std::chrono::duration<double>(Clock::now() - begin).count();
        mappingRuns_ += trainer.state().history.back().mappingRunsTotal;
        return {label, trainer.state(), reason, seconds};
    }

    std::filesystem::path file(const std::string& name) const { return settings_.output / name; }

    void writeText(const std::string& name, const std::string& text) {
        io::writeFileAtomically(file(name), text);
        written_.push_back(name);
    }

    // Long-format history of several runs: one row per run and iteration.
    void writeHistories(const std::string& name, const std::vector<SwarmRun>& runs) {
        std::size_t swarms = 0;
        for (const SwarmRun& run : runs) {
            swarms = std::max(swarms, run.state.swarms.size());
        }
        std::string csv = "run,variant,particles,iteration,mapping_runs_per_swarm,median,best";
        for (std::size_t s = 0; s < swarms; ++s) {
            csv += ",swarm_" + std::to_string(s + 1);
        }
        csv += '\n';
        for (const SwarmRun& run : runs) {
            for (const training::IterationRecord& record : run.state.history) {
                csv += run.label + ',' +
                       std::string(training::toString(run.state.options.variant)) + ',' +
                       std::to_string(run.state.options.particles) + ',' +
                       std::to_string(record.iteration) + ',' +
                       std::to_string(record.mappingRunsPerSwarm) + ',' +
                       training::formatExact(record.median) + ',' +
                       training::formatExact(
                           *std::min_element(record.swarmBest.begin(), record.swarmBest.end()));
                for (double best : record.swarmBest) {
                    csv += ',' + training::formatExact(best);
                }
                csv += '\n';
            }
        }
        writeText(name, csv);
    }

#ifdef FACEMAP_HAVE_REPORT
    void plot(const std::string& name, const report::Figure& figure) {
        report::savePng(figure, file(name));
        written_.push_back(name);
        markdown_ << "![" << figure.title << "](" << name << ")\n\n";
    }
#endif
    // A picture written by other means (a render), listed and shown in the Markdown.
    void image(const std::string& name, const std::string& title) {
        written_.push_back(name);
        markdown_ << "![" << title << "](" << name << ")\n\n";
    }

    void noPlotsNote() {
#ifndef FACEMAP_HAVE_REPORT
        markdown_ << "_Charts are drawn only by GUI builds (FACEMAP_BUILD_GUI=ON); this build "
                     "wrote the CSV files only._\n\n";
#endif
    }

    std::ostringstream& markdown() {
        return markdown_;
    }

    // Writes NAME.md with the run time and file list, and says what was written.
    void finish(const std::string& title) {
        const double seconds = std::chrono::duration<double>(Clock::now() - start_).count();
        const double cpu = processCpuSeconds() - startCpu_;
        std::ostringstream header;
        header << "# " << title << "\n\n"
               << "Budget: " << (quick() ? "quick (`--quick`, for tests)" : "full") << ". Seed "
               << settings_.seed << ". Run time " << std::fixed << std::setprecision(1) << seconds
               << " s on " << threadsLabel() << " for " << mappingRuns_ << " evaluations";
        if (mappingRuns_ > 0 && seconds > 0.0) {
            header << " (" << std::setprecision(0) << static_cast<double>(mappingRuns_) / seconds
                   << " per second)";
        }
        // CPU time says what the work costs even when other processes share the cores.
        header << "; " << std::setprecision(1) << cpu << " s of CPU time";
        if (startLoad_ >= 0.0) {
            header << " (load average " << startLoad_ << " when it started)";
        }
        header << ".\n\n";
        std::string text = header.str() + markdown_.str();
        text += "Files: ";
        for (std::size_t i = 0; i < written_.size(); ++i) {
            text += (i ? ", " : "") + ("`" + written_[i] + "`");
        }
        text += ".\n";
        writeText(settings_.name + ".md", text);
        std::cout << settings_.name << ": " << std::fixed << std::setprecision(1) << seconds
                  << " s, " << mappingRuns_ << " evaluations; wrote " << written_.size()
                  << " files to " << settings_.output.string() << "\n";
    }

  private:
    static double processCpuSeconds() {
        rusage usage{};
        getrusage(RUSAGE_SELF, &usage);
        const auto seconds = [](const timeval& t) {
            return static_cast<double>(t.tv_sec) + static_cast<double>(t.tv_usec) * 1e-6;
        };
        return seconds(usage.ru_utime) + seconds(usage.ru_stime);
    }

    std::string threadsLabel() const {
        return settings_.threads > 0
                   ? std::to_string(settings_.threads) + " thread(s)"
                   : "every core (" +
                         std::to_string(std::max(1u, std::thread::hardware_concurrency())) + ")";
    }

    CliContext& context_;
    ExperimentSettings settings_;
    Clock::time_point start_;
    double startCpu_ = 0.0;
    double startLoad_ = -1.0;
    std::optional<MappingPair> pair_;
    std::map<std::string, fec::RegionProblem> problems_;
    std::ostringstream markdown_;
    std::vector<std::string> written_;
    std::int64_t mappingRuns_ = 0;
};

std::string fixed(double value, int digits = 4) {
    std::ostringstream out;
    out << std::fixed << std::setprecision(digits) << value;
    return out.str();
}

TrainingOptions swarmOptions(const Experiment& experiment, PsoVariant variant, int particles,
                             int swarms, int iterations) {
    TrainingOptions options;
    options.variant = variant;
    options.particles = particles;
    options.swarms = swarms;
    options.iterations = iterations;
    options.seed = experiment.settings().seed;
    return options;
}

double manualFitness(const fec::RegionProblem& problem) {
    return problem.evaluate(fec::MappingParameters::manualDefaults().position()).parts.fitness;
}

#ifdef FACEMAP_HAVE_REPORT
report::Series medianSeries(const SwarmRun& run, std::string name, bool byRuns = false,
                            int colour = -1) {
    report::Series series;
    series.name = std::move(name);
    series.colour = colour;
    for (const training::IterationRecord& record : run.state.history) {
        series.x.push_back(byRuns ? static_cast<double>(record.mappingRunsPerSwarm)
                                  : record.iteration);
        series.y.push_back(record.median);
    }
    return series;
}

std::vector<report::Series> swarmSeries(const SwarmRun& run, int colour) {
    std::vector<report::Series> all;
    for (std::size_t s = 0; s < run.state.swarms.size(); ++s) {
        report::Series series;
        series.colour = colour;
        series.thin = true;
        for (const training::IterationRecord& record : run.state.history) {
            series.x.push_back(record.iteration);
            series.y.push_back(record.swarmBest[s]);
        }
        all.push_back(std::move(series));
    }
    return all;
}
#endif

// --------------------------------------------------------------------------------------------
// eq16: the optimiser alone, on the thesis's test function (Figs. 19-20).

void experimentEq16(Experiment& experiment) {
    const bool quick = experiment.quick();
    const int swarms = quick ? 3 : 10;
    const int particles = quick ? 20 : 50;
    const int iterations = quick ? 30 : 100;
    const training::ThesisTestFunction objective;
    const std::vector<int> snapshots{1, 5, 10, 30};
    std::map<int, std::vector<std::pair<double, double>>> original;  // Fig. 20: swarm 1
    std::vector<SwarmRun> runs;
    for (PsoVariant variant : {PsoVariant::Constrained, PsoVariant::Original}) {
        runs.push_back(experiment.train(
            objective, swarmOptions(experiment, variant, particles, swarms, iterations),
            std::string(training::toString(variant)), [&](const TrainingState& state) {
                if (variant == PsoVariant::Original &&
                    std::find(snapshots.begin(), snapshots.end(), state.iteration) !=
                        snapshots.end()) {
                    for (const training::Particle& p : state.swarms.front().particles) {
                        original[state.iteration].emplace_back(p.position[0], p.position[1]);
                    }
                }
            }));
    }
    experiment.writeHistories("eq16.csv", runs);
    std::string positions = "iteration,particle,x,y\n";
    for (const auto& [iteration, points] : original) {
        for (std::size_t p = 0; p < points.size(); ++p) {
            positions += std::to_string(iteration) + ',' + std::to_string(p) + ',' +
                         training::formatExact(points[p].first) + ',' +
                         training::formatExact(points[p].second) + '\n';
        }
    }
    experiment.writeText("eq16-original-positions.csv", positions);

    auto& md = experiment.markdown();
    md << "Test function (16), z = 2x^2 + 2y^2 - cos(2 pi x) - cos(4 pi x) - cos(3 pi y), "
          "global minimum -3 at the origin. "
       << swarms << " swarms x " << particles << " particles x " << iterations
       << " iterations; the constrained PSO keeps [-1, 1]^2, the original PSO starts in "
          "[0, 1]^2 with no bounds.\n\n"
       << "| PSO | best fitness | at (x, y) | distance to origin | median of swarm bests | "
          "swarms within 1e-3 of -3 |\n|---|---|---|---|---|---|\n";
    for (const SwarmRun& run : runs) {
        const training::Swarm& best =
            run.state.swarms[static_cast<std::size_t>(run.state.bestSwarm())];
        int within = 0;
        for (const training::Swarm& swarm : run.state.swarms) {
            within += std::abs(swarm.bestFitness + 3.0) <= 1e-3 ? 1 : 0;
        }
        md << "| " << run.label << " | " << fixed(best.bestFitness, 6) << " | ("
           << fixed(best.bestPosition[0], 5) << ", " << fixed(best.bestPosition[1], 5) << ") | "
           << std::scientific << std::setprecision(2)
           << std::hypot(best.bestPosition[0], best.bestPosition[1]) << std::defaultfloat << " | "
           << fixed(run.state.history.back().median, 6) << " | " << within << " of "
           << run.state.swarms.size() << " |\n";
    }
    md << "\n";
#ifdef FACEMAP_HAVE_REPORT
    report::Figure figure;
    figure.title = "Eq. (16): median best fitness above the minimum";
    report::Panel curves;
    curves.xLabel = "iteration";
    curves.yLabel = "median best fitness + 3";
    curves.logY = true;
    for (std::size_t r = 0; r < runs.size(); ++r) {
        report::Series series = medianSeries(runs[r], runs[r].label, false, static_cast<int>(r));
        for (double& y : series.y) {
            y = std::max(y + 3.0, 1e-16);
        }
        curves.series.push_back(std::move(series));
    }
    figure.panels.push_back(curves);
    experiment.plot("eq16.png", figure);

    report::Figure scatter;
    scatter.title = "Original PSO on eq. (16), swarm 1 (thesis Fig. 20)";
    scatter.columns = 2;
    scatter.height = 900;
    for (const auto& [iteration, points] : original) {
        report::Panel panel;
        panel.title = "iteration " + std::to_string(iteration);
        panel.xLabel = "x";
        panel.yLabel = "y";
        report::Series particlesSeries{"particles", {}, {}, report::SeriesStyle::Points, 0};
        for (const auto& [x, y] : points) {
            particlesSeries.x.push_back(x);
            particlesSeries.y.push_back(y);
        }
        panel.series.push_back(particlesSeries);
        panel.series.push_back({"minimum", {0.0}, {0.0}, report::SeriesStyle::Points, 1});
        scatter.panels.push_back(panel);
    }
    experiment.plot("eq16-original-positions.png", scatter);
#endif
    experiment.noPlotsNote();
    experiment.finish("Eq. (16): the PSO on the thesis's test function");
}

// --------------------------------------------------------------------------------------------
// table5: original PSO, iterations until the median best reaches the manual parameters.

void experimentTable5(Experiment& experiment) {
    const bool quick = experiment.quick();
    const std::vector<int> sizes =
        quick ? std::vector<int>{10, 50} : std::vector<int>{10, 50, 100, 250, 500, 1000};
    const int swarms = quick ? 3 : 10;
    const int limit = quick ? 10 : 100;
    const fec::RegionProblem& mouth = experiment.region("mouth");
    const training::RegionMappingObjective objective(mouth);
    const double target = manualFitness(mouth);
    std::vector<SwarmRun> runs;
    std::string csv =
        "particles,swarms,reached,iterations,mapping_runs,median_at_stop,target_fitness,seconds\n";
    auto& md = experiment.markdown();
    md << "Original PSO on the " << experiment.facesLabel() << " mouth, " << swarms
       << " independent swarms; each run stops when the median of the swarm bests reaches the "
          "fitness of the manual parameters (every weight 1, r_s = 2, r_d = 0.5): "
       << fixed(target, 6) << ", or after " << limit << " iterations.\n\n"
       << "| # of Particles | # of Iterations to Desired Result | # of Mapping Runs | median "
          "at stop |\n|---|---|---|---|\n";
    std::size_t firstIteration = 0;
    for (int particles : sizes) {
        TrainingOptions options =
            swarmOptions(experiment, PsoVariant::Original, particles, swarms, limit);
        options.targetFitness = target;
        SwarmRun run = experiment.train(objective, options, std::to_string(particles));
        const bool reached = run.reason == training::StopReason::TargetReached;
        const training::IterationRecord& last = run.state.history.back();
        csv += std::to_string(particles) + ',' + std::to_string(swarms) + ',' +
               (reached ? "yes" : "no") + ',' + std::to_string(last.iteration) + ',' +
               std::to_string(last.mappingRunsPerSwarm) + ',' + training::formatExact(last.median) +
               ',' + training::formatExact(target) + ',' + fixed(run.seconds, 2) + '\n';
        firstIteration += reached && last.iteration == 1 ? 1 : 0;
        md << "| " << particles << " | "
           << (reached ? std::to_string(last.iteration)
                       : "not reached in " + std::to_string(last.iteration))
           << " | " << last.mappingRunsPerSwarm << " | " << fixed(last.median) << " |\n";
        runs.push_back(std::move(run));
    }
    md << "\nMapping runs are iterations x particles (per swarm), as the thesis counts them. "
          "Thesis Table 5 (its faces, goal 3.0054): 10: 21 / 210, 50: 18 / 900, 100: 18 / 1800, "
          "250: 9 / 2250, 500: 9 / 4500, 1000: 10 / 10000.\n\n";
    if (firstIteration == sizes.size()) {
        md << "Every swarm size reached the goal with its random initial particles: on these "
              "faces the manual parameters are easy to beat (the thesis found the same for its "
              "constrained PSO, 4.2), so the goal says little here; Figs. 30-31 compare the "
              "variants at equal budgets instead.\n\n";
    }
    experiment.writeText("table5.csv", csv);
    experiment.writeHistories("table5-history.csv", runs);
#ifdef FACEMAP_HAVE_REPORT
    report::Figure figure;
    figure.title =
        "Table 5: original PSO, median best fitness until the manual parameters' fitness";
    report::Panel panel;
    panel.xLabel = "iteration";
    panel.yLabel = "median best fitness";
    for (std::size_t r = 0; r < runs.size(); ++r) {
        panel.series.push_back(
            medianSeries(runs[r], runs[r].label + " particles", false, static_cast<int>(r)));
    }
    panel.references.push_back({"manual parameters " + fixed(target), target});
    // Iterations start at 1; a run that stops there is a single dot, so keep 0 .. last + 1.
    int lastIteration = 1;
    for (const SwarmRun& run : runs) {
        lastIteration = std::max(lastIteration, run.state.history.back().iteration);
    }
    panel.xMin = 0.0;
    panel.xMax = static_cast<double>(lastIteration) + 1.0;
    panel.integerX = true;
    // Single dots give no range to fit; frame the medians and the goal.
    double low = target;
    double high = target;
    for (const SwarmRun& run : runs) {
        for (const training::IterationRecord& record : run.state.history) {
            low = std::min(low, record.median);
            high = std::max(high, record.median);
        }
    }
    const double air = 0.15 * std::max(high - low, 1e-3);
    panel.yMin = low - air;
    panel.yMax = high + air;
    figure.panels.push_back(panel);
    experiment.plot("table5.png", figure);
#endif
    experiment.noPlotsNote();
    experiment.finish("Table 5: particles needed by the original PSO");
}

// --------------------------------------------------------------------------------------------
// fig30 / fig31: original vs constrained, and constrained swarm sizes, at equal budgets.

struct BudgetRuns {
    std::vector<int> sizes;
    int swarms = 10;
    int budget = 8000;  // mapping runs per swarm
};

BudgetRuns budgetRuns(const Experiment& experiment) {
    return experiment.quick() ? BudgetRuns{{10, 20}, 3, 200} : BudgetRuns{{10, 50, 100}, 10, 8000};
}

void experimentFig30(Experiment& experiment, bool constrainedOnly) {
    const BudgetRuns plan = budgetRuns(experiment);
    const fec::RegionProblem& mouth = experiment.region("mouth");
    const training::RegionMappingObjective objective(mouth);
    std::vector<PsoVariant> variants{PsoVariant::Constrained};
    if (!constrainedOnly) {
        variants.insert(variants.begin(), PsoVariant::Original);
    }
    std::vector<SwarmRun> runs;
    for (int particles : plan.sizes) {
        for (PsoVariant variant : variants) {
            runs.push_back(experiment.train(
                objective,
                swarmOptions(experiment, variant, particles, plan.swarms, plan.budget / particles),
                std::string(training::toString(variant)) + "-" + std::to_string(particles)));
        }
    }
    const std::string name = constrainedOnly ? "fig31" : "fig30";
    experiment.writeHistories(name + ".csv", runs);
    auto& md = experiment.markdown();
    md << (constrainedOnly ? "Constrained PSO" : "Original vs constrained PSO") << " on the "
       << experiment.facesLabel() << " mouth, " << plan.swarms << " swarms, " << plan.budget
       << " mapping runs per swarm (iterations = " << plan.budget << " / particles).\n\n"
       << "| PSO | particles | iterations | median best after 1 iteration | after 25% | after "
          "50% | at the end | best swarm |\n|---|---|---|---|---|---|---|---|\n";
    for (const SwarmRun& run : runs) {
        const auto& history = run.state.history;
        const auto at = [&](double fraction) {
            const std::size_t index = static_cast<std::size_t>(
                std::max(0.0, std::ceil(fraction * static_cast<double>(history.size())) - 1));
            return fixed(history[index].median);
        };
        md << "| " << training::toString(run.state.options.variant) << " | "
           << run.state.options.particles << " | " << history.size() << " | "
           << fixed(history.front().median) << " | " << at(0.25) << " | " << at(0.5) << " | "
           << fixed(history.back().median) << " | "
           << fixed(run.state.swarms[static_cast<std::size_t>(run.state.bestSwarm())].bestFitness)
           << " |\n";
    }
    md << "\nThe manual parameters' fitness on this region is " << fixed(manualFitness(mouth))
       << ".\n\n";
#ifdef FACEMAP_HAVE_REPORT
    report::Figure figure;
    if (constrainedOnly) {
        figure.title = "Fig. 31: constrained PSO swarm sizes at " + std::to_string(plan.budget) +
                       " mapping runs";
        report::Panel panel;
        panel.xLabel = "mapping runs per swarm";
        panel.yLabel = "median best fitness";
        for (std::size_t r = 0; r < runs.size(); ++r) {
            panel.series.push_back(medianSeries(
                runs[r], std::to_string(runs[r].state.options.particles) + " particles", true,
                static_cast<int>(r)));
        }
        figure.panels.push_back(panel);
    } else {
        figure.title = "Fig. 30: median best fitness, original vs constrained PSO";
        figure.columns = static_cast<int>(plan.sizes.size());
        figure.width = 1400;
        figure.height = 550;
        for (std::size_t i = 0; i < plan.sizes.size(); ++i) {
            report::Panel panel;
            panel.title = std::to_string(plan.sizes[i]) + " particles per swarm";
            panel.xLabel = "iteration";
            panel.yLabel = "median best fitness";
            panel.series.push_back(medianSeries(runs[2 * i], "original", false, 1));
            panel.series.push_back(medianSeries(runs[2 * i + 1], "constrained", false, 0));
            figure.panels.push_back(panel);
        }
    }
    experiment.plot(name + ".png", figure);
#endif
    experiment.noPlotsNote();
    experiment.finish(constrainedOnly ? "Fig. 31: swarm sizes of the constrained PSO"
                                      : "Fig. 30: original vs constrained PSO");
}

// --------------------------------------------------------------------------------------------
// fig26 (Figs. 26-29): particle speed and distance to the swarm mean, original PSO.

struct Spread {
    std::vector<double> distance;
    std::vector<double> speed;
};

Spread spreadOf(const TrainingState& state) {
    Spread spread;
    const std::size_t dims = state.bounds.size();
    for (const training::Swarm& swarm : state.swarms) {
        std::vector<double> mean(dims, 0.0);
        for (const training::Particle& p : swarm.particles) {
            for (std::size_t d = 0; d < dims; ++d) {
                mean[d] += p.position[d];
            }
        }
        for (double& m : mean) {
            m /= static_cast<double>(swarm.particles.size());
        }
        for (const training::Particle& p : swarm.particles) {
            double distance = 0.0;
            double speed = 0.0;
            for (std::size_t d = 0; d < dims; ++d) {
                distance += (p.position[d] - mean[d]) * (p.position[d] - mean[d]);
                speed += p.velocity[d] * p.velocity[d];
            }
            spread.distance.push_back(std::sqrt(distance));
            spread.speed.push_back(std::sqrt(speed));
        }
    }
    return spread;
}

double medianOf(std::vector<double> values) {
    return training::median(values);
}

void experimentFig26(Experiment& experiment) {
    const bool quick = experiment.quick();
    const int swarms = quick ? 3 : 10;
    const int limit = quick ? 10 : 100;
    const int longIterations = quick ? 40 : 400;
    const fec::RegionProblem& mouth = experiment.region("mouth");
    const training::RegionMappingObjective objective(mouth);
    const double target = manualFitness(mouth);
    struct Case {
        std::string figure;
        int particles;
        bool untilTarget;
    };
    const std::vector<Case> cases =
        quick ? std::vector<Case>{{"fig26", 10, true}, {"fig27", 50, true}, {"fig29", 10, false}}
              : std::vector<Case>{{"fig26", 10, true},
                                  {"fig27", 100, true},
                                  {"fig28", 1000, true},
                                  {"fig29", 10, false}};
    std::string csv = "figure,particles,iteration,swarm,particle,distance_to_swarm_mean,speed\n";
#ifdef FACEMAP_HAVE_REPORT
    // Drawn after the table: an image between its rows would split the Markdown table.
    std::vector<std::pair<std::string, report::Figure>> figures;
#endif
    auto& md = experiment.markdown();
    md << "Original PSO on the " << experiment.facesLabel() << " mouth, " << swarms
       << " swarms. Figs. 26-28: at the iteration where the median best first reaches the manual "
          "parameters' fitness ("
       << fixed(target, 6) << ", at most " << limit << " iterations); Fig. 29: 10 particles after "
       << longIterations
       << " iterations. Distance: from each particle to its swarm's mean position; speed: the "
          "length of its velocity (32 dimensions; the initial box [0, 1]^32 has diameter "
          "5.66).\n\n"
       << "| figure | particles | iteration | median distance | max distance | median speed | "
          "max speed |\n|---|---|---|---|---|---|---|\n";
    for (const Case& c : cases) {
        TrainingOptions options = swarmOptions(experiment, PsoVariant::Original, c.particles,
                                               swarms, c.untilTarget ? limit : longIterations);
        if (c.untilTarget) {
            options.targetFitness = target;
        }
        const SwarmRun run = experiment.train(objective, options, c.figure);
        const Spread spread = spreadOf(run.state);
        for (std::size_t i = 0; i < spread.speed.size(); ++i) {
            csv += c.figure + ',' + std::to_string(c.particles) + ',' +
                   std::to_string(run.state.iteration) + ',' +
                   std::to_string(i / static_cast<std::size_t>(c.particles) + 1) + ',' +
                   std::to_string(i % static_cast<std::size_t>(c.particles)) + ',' +
                   training::formatExact(spread.distance[i]) + ',' +
                   training::formatExact(spread.speed[i]) + '\n';
        }
        md << "| " << c.figure << " | " << c.particles << " | " << run.state.iteration
           << (c.untilTarget && run.reason != training::StopReason::TargetReached
                   ? " (target not reached)"
                   : "")
           << " | " << std::setprecision(4) << medianOf(spread.distance) << " | "
           << *std::max_element(spread.distance.begin(), spread.distance.end()) << " | "
           << medianOf(spread.speed) << " | "
           << *std::max_element(spread.speed.begin(), spread.speed.end()) << std::defaultfloat
           << " |\n";
#ifdef FACEMAP_HAVE_REPORT
        report::Figure figure;
        figure.title = c.figure + ": distance and speed, " + std::to_string(c.particles) +
                       " particle swarms, iteration " + std::to_string(run.state.iteration);
        figure.columns = 2;
        figure.height = 500;
        report::Panel distance;
        distance.xLabel = "distance to the swarm mean";
        distance.yLabel = "particles";
        distance.bars.push_back(report::histogram(spread.distance, 20));
        report::Panel speed;
        speed.xLabel = "speed (|v| per iteration)";
        speed.yLabel = "particles";
        speed.bars.push_back(report::histogram(spread.speed, 20));
        speed.bars.back().colour = 1;
        figure.panels = {distance, speed};
        figures.emplace_back(c.figure + ".png", std::move(figure));
#endif
    }
    md << "\n";
#ifdef FACEMAP_HAVE_REPORT
    for (const auto& [name, figure] : figures) {
        experiment.plot(name, figure);
    }
#endif
    experiment.writeText("fig26.csv", csv);
    experiment.noPlotsNote();
    experiment.finish("Figs. 26-29: particle distance and speed of the original PSO");
}

#ifdef FACEMAP_HAVE_RENDER
// Thesis Figs. 33-34 and Appendix 2: the best swarm's mappings of a region as source | target
// pairs, the pairs that the backward mapping restores exactly first, one per source parameter,
// each at its strongest intensity.
void renderRegionPairs(Experiment& experiment, const fec::RegionProblem& problem,
                       const fec::RegionMapping& mapping, const std::vector<double>& position,
                       const std::string& file, std::size_t maxPairs) {
    const MappingPair& faces = experiment.faces();
    const fec::RegionEvaluation evaluation = problem.evaluate(position);
    struct Candidate {
        std::size_t entry;
        bool restored;
    };
    std::vector<Candidate> candidates;
    for (std::size_t k = 0; k < mapping.forward.size(); ++k) {
        const fec::MappingPair& pair = mapping.forward[k];
        if (!pair.target) {
            continue;
        }
        // The strongest intensity of this source parameter that mapped.
        bool stronger = false;
        for (std::size_t j = 0; j < mapping.forward.size(); ++j) {
            const fec::MappingPair& other = mapping.forward[j];
            stronger =
                stronger || (other.target && other.source.parameter == pair.source.parameter &&
                             std::abs(other.source.intensity) > std::abs(pair.source.intensity));
        }
        if (!stronger) {
            candidates.push_back({k, evaluation.reconstructed[k] == static_cast<int>(k)});
        }
    }
    std::stable_sort(
        candidates.begin(), candidates.end(),
        [](const Candidate& a, const Candidate& b) { return a.restored && !b.restored; });
    if (candidates.size() > maxPairs) {
        candidates.resize(maxPairs);
    }
    if (candidates.empty()) {
        experiment.markdown() << "_No successful mapping to show for " << mapping.region
                              << "._\n\n";
        return;
    }
    std::vector<std::unique_ptr<render::FaceScene>> scenes;
    const auto scene = [&](const LoadedFace& face, const ExpressionSet& set,
                           const fec::ExpressionRef& expression, bool restored) {
        auto result = std::make_unique<render::FaceScene>();
        result->setMesh(face.model->neutral);
        result->setPositions(
            set.expressions[static_cast<std::size_t>(expression.expression)].positions);
        if (face.regions) {
            result->setRegionColours(*face.regions);
        }
        result->setCaption(
            face.model->name + "  " + expression.label + (restored ? "  (restored)" : ""), 14);
        scenes.push_back(std::move(result));
    };
    for (const Candidate& candidate : candidates) {
        const fec::MappingPair& pair = mapping.forward[candidate.entry];
        scene(faces.source, faces.sourceSet, pair.source, candidate.restored);
        scene(faces.target, faces.targetSet, *pair.target, false);
    }
    std::vector<render::FaceScene*> pointers;
    for (const auto& s : scenes) {
        pointers.push_back(s.get());
    }
    render::OffscreenRenderer renderer;
    render::writePng(renderer.renderGrid(pointers, 2, 420, 420), experiment.file(file));
    experiment.image(file, mapping.region + ": source | target");
}
#endif

// --------------------------------------------------------------------------------------------
// table6 (and Fig. 32): constrained PSO on every region.

void experimentTable6(Experiment& experiment) {
    const bool quick = experiment.quick();
    const int swarms = quick ? 3 : 10;
    const int particles = quick ? 10 : 50;
    const int iterations = quick ? 10 : 100;
    const std::vector<std::string> regions{"mouth", "jaw", "left_eyebrow", "right_eyebrow"};
    struct Thesis {
        const char* mean;
        const char* std;
        int restored;
        const char* unique;
    };
    const std::map<std::string, Thesis> thesis{{"mouth", {"0.095", "0.029", 4, "12 of 20"}},
                                               {"jaw", {"0.625", "N/A", 3, "3 of 4"}},
                                               {"left_eyebrow", {"0.358", "0.102", 4, "5 of 8"}},
                                               {"right_eyebrow", {"0.423", "0.088", 4, "5 of 8"}}};
    std::vector<SwarmRun> runs;
    std::vector<fec::FitnessParts> parts;
    std::vector<RegionResult> results;
    std::string csv =
        "region,criterion,fitness,mean_error,std_error,perfectly_restored,unique_mappings,"
        "target_expressions,source_expressions,fit_map,fit_restored,fit_lost,fit_lost_lower_bound,"
        "failed_forward,failed_backward,best_swarm,median_best,seconds\n";
    for (const std::string& name : regions) {
        const fec::RegionProblem& problem = experiment.region(name);
        const training::RegionMappingObjective objective(problem);
        SwarmRun run = experiment.train(
            objective,
            swarmOptions(experiment, PsoVariant::Constrained, particles, swarms, iterations), name);
        const int bestSwarm = run.state.bestSwarm();
        const training::Swarm& best = run.state.swarms[static_cast<std::size_t>(bestSwarm)];
        const fec::RegionEvaluation evaluation = problem.evaluate(best.bestPosition);
        const fec::FitnessParts& p = evaluation.parts;
        csv += name + ',' + std::string(fec::toString(problem.criterion())) + ',' +
               training::formatExact(p.fitness) + ',' + training::formatExact(p.vertexErrorMean) +
               ',' + training::formatExact(p.vertexErrorStd) + ',' + std::to_string(p.nRestored) +
               ',' + std::to_string(p.m2) + ',' + std::to_string(p.nEb) + ',' +
               std::to_string(p.m1) + ',' + training::formatExact(p.fitMap) + ',' +
               training::formatExact(p.fitRestored) + ',' + training::formatExact(p.fitLost) + ',' +
               training::formatExact(p.fitLostLowerBound) + ',' + std::to_string(p.failedForward) +
               ',' + std::to_string(p.failedBackward) + ',' + std::to_string(bestSwarm + 1) + ',' +
               training::formatExact(run.state.history.back().median) + ',' +
               fixed(run.seconds, 2) + '\n';
        // The best swarm's result as a run directory, as `facemap train` writes it.
        const RunDirectory directory{experiment.file("table6-" + name)};
        std::filesystem::create_directories(directory.root);
        const nlohmann::json description = problemDescription(experiment.faces(), name, {});
        writeIterationFiles(directory, {run.state, description});
        writeFinalFiles(directory, experiment.faces(), run.state, description, problem, {},
                        run.reason);
        parts.push_back(p);
        results.push_back({&problem, best.bestPosition});
        runs.push_back(std::move(run));
    }
    experiment.writeText("table6.csv", csv);
    // All four regions in one table, with the whole-face combination (end of thesis 3.8.1).
    const fec::MappingTable table = mappingTable(experiment.faces(), results, {});
    fec::saveMappingTable(experiment.file("table6-mapping-table.json"), table);
    fec::saveMappingTableCsv(experiment.file("table6-mapping-table.csv"), table);
    experiment.writeHistories("table6-history.csv", runs);

    auto& md = experiment.markdown();
    md << "Constrained PSO, " << swarms << " swarms x " << particles << " particles x "
       << iterations << " iterations per region (" << swarms * particles * iterations
       << " mapping runs each), " << experiment.facesLabel()
       << ". The best swarm's best parameters; error per vertex scaled to each vertex's largest "
          "movement (mean and sample standard deviation over the region's active source "
          "vertices).\n\n"
       << "| Region | Mean Error Per Vertex | Standard Deviation of Error | Perfectly Restored "
          "Mappings | Unique Mappings | fitness | failed forward | thesis (mean / std / restored "
          "/ unique) |\n|---|---|---|---|---|---|---|---|\n";
    for (std::size_t r = 0; r < regions.size(); ++r) {
        const fec::FitnessParts& p = parts[r];
        const Thesis& t = thesis.at(regions[r]);
        md << "| " << regions[r] << " | " << fixed(p.vertexErrorMean, 3) << " | "
           << fixed(p.vertexErrorStd, 3) << " | " << p.nRestored << " of " << p.m1 << " | " << p.m2
           << " of " << p.nEb << " | " << fixed(p.fitness) << " | " << p.failedForward << " of "
           << p.m1 << " | " << t.mean << " / " << t.std << " / " << t.restored << " / " << t.unique
           << " |\n";
    }
    md << "\nThe thesis's faces differ from ours (its muscle face had 4 jaw and 20 mouth "
          "expressions), so the numbers are not comparable one to one; the columns are. Per "
          "region, `table6-<region>/` holds the best parameters and the mapping table; "
          "`table6-mapping-table.json` (and `.csv`) has all four regions and the combined "
          "whole-face table.\n\n";
#ifdef FACEMAP_HAVE_REPORT
    report::Figure figure;
    figure.title = "Fig. 32: best fitness per iteration (median bold, each swarm thin)";
    figure.columns = 2;
    figure.height = 900;
    for (std::size_t r = 0; r < runs.size(); ++r) {
        report::Panel panel;
        panel.title = regions[r];
        panel.xLabel = "iteration";
        panel.yLabel = "best fitness";
        panel.series = swarmSeries(runs[r], 5);
        panel.series.front().name = "each swarm";
        panel.series.push_back(medianSeries(runs[r], "median", false, 0));
        figure.panels.push_back(panel);
    }
    experiment.plot("fig32.png", figure);
#endif
#ifdef FACEMAP_HAVE_RENDER
    for (std::size_t r = 0; r < regions.size(); ++r) {
        renderRegionPairs(experiment, *results[r].problem, table.regions[r], results[r].position,
                          "table6-" + regions[r] + ".png", quick ? 2 : 4);
    }
#endif
    experiment.noPlotsNote();
    experiment.finish("Table 6: mapping results for all regions");
}

}  // namespace

void addExperimentCommand(CLI::App& app, CliContext& context) {
    auto* command = app.add_subcommand(
        "experiment", "Reproduce an experiment of thesis chapter 4 (ALGORITHM.md section 8)");
    auto settings = std::make_shared<ExperimentSettings>();
    auto output = std::make_shared<std::string>();
    command->add_option("NAME", settings->name, "Experiment")
        ->required()
        ->check(CLI::IsMember({"table5", "fig30", "fig31", "fig26", "table6", "eq16"}));
    command->add_option("-o,--output", *output, "Directory for CSV, Markdown and PNG files")
        ->required();
    command->add_flag("--quick", settings->quick, "Small budget (for tests)");
    command->add_option("--threads", settings->threads, "Worker threads (0: every core)")
        ->check(CLI::NonNegativeNumber)
        ->capture_default_str();
    command->add_option("--seed", settings->seed, "Random seed")->capture_default_str();
    command->add_option("--source", settings->source, "Source face")->capture_default_str();
    command->add_option("--target", settings->target, "Target face")->capture_default_str();
    command->callback([&context, settings, output] {
        context.run([&] {
            settings->output = *output;
            Experiment experiment(context, *settings);
            const std::map<std::string, std::function<void(Experiment&)>> experiments{
                {"eq16", experimentEq16},
                {"table5", experimentTable5},
                {"fig30", [](Experiment& e) { experimentFig30(e, false); }},
                {"fig31", [](Experiment& e) { experimentFig30(e, true); }},
                {"fig26", experimentFig26},
                {"table6", experimentTable6}};
            experiments.at(settings->name)(experiment);
        });
    });
}

}  // namespace fm::cli
