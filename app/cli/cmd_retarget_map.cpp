// facemap retarget-map SOURCE TARGET --region R [--region R ...] [--blended]
//                      [--switch-penalty X] [--particles N --iterations N --swarms N --seed S]
//                      [-o table.json] [--compare report.md]
// A mapping table made for retargeting: fec's mapping with the selection variants of
// fm::retarget (switch penalty, blended targets), with the manual parameters or a short
// constrained PSO on the variant's own fitness. --compare maps every region three ways
// (one-to-one, one-to-one with the switch penalty, blended) and prints a Markdown table.

#include <iomanip>
#include <iostream>
#include <sstream>

#include "cli_context.hpp"
#include "facemap/core/error.hpp"
#include "facemap/fec/mapping_table_io.hpp"
#include "facemap/io/files.hpp"
#include "facemap/retarget/selection.hpp"
#include "facemap/training/mapping_objective.hpp"
#include "facemap/training/pso.hpp"
#include "training_support.hpp"

namespace fm::cli {
namespace {

class SelectionObjective final : public training::Objective {
  public:
    SelectionObjective(const fec::RegionProblem& problem, const MappingPair& pair,
                       retarget::SelectionOptions options)
        : problem_(problem), pair_(pair), options_(options) {}
    [[nodiscard]] int dimensions() const override { return fec::kPositionDimensions; }
    [[nodiscard]] std::vector<training::Interval> bounds() const override {
        return training::mappingBounds();
    }
    [[nodiscard]] double evaluate(std::span<const double> position,
                                  training::ObjectiveWorkspace&) const override {
        for (double x : position) {
            if (!std::isfinite(x)) {
                return std::numeric_limits<double>::infinity();
            }
        }
        return retarget::selectionFitness(problem_, pair_.sourceSet, pair_.targetSet, position,
                                          options_);
    }

  private:
    const fec::RegionProblem& problem_;
    const MappingPair& pair_;
    retarget::SelectionOptions options_;
};

struct Budget {
    int particles = 10;
    int iterations = 0;  // 0: manual parameters only
    int swarms = 1;
    std::uint64_t seed = 1;
};

// The parameters to use: manual, or the best of a short PSO on the variant's fitness.
std::vector<double> train(const fec::RegionProblem& problem, const MappingPair& pair,
                          const retarget::SelectionOptions& options, const Budget& budget) {
    const auto manual = fec::MappingParameters::manualDefaults().position();
    if (budget.iterations <= 0) {
        return {manual.begin(), manual.end()};
    }
    const SelectionObjective objective(problem, pair, options);
    training::TrainingOptions o;
    o.particles = budget.particles;
    o.iterations = budget.iterations;
    o.swarms = budget.swarms;
    o.seed = budget.seed;
    training::SwarmTrainer trainer(objective, o);
    trainer.setThreads(1);
    (void)trainer.run();
    const training::TrainingState& state = trainer.state();
    return state.swarms[static_cast<std::size_t>(state.bestSwarm())].bestPosition;
}

std::string row(const std::string& region, const std::string& mode, const std::string& params,
                const retarget::RegionSelection& s) {
    const fec::FitnessParts& p = s.mapping.parts;
    std::ostringstream out;
    out << std::setprecision(4) << "| " << region << " | " << mode << " | " << params << " | "
        << p.fitness << " | " << p.vertexErrorMean << " / " << p.vertexErrorStd << " | "
        << p.nRestored << " | " << p.m2 << " of " << p.nEb << " | " << p.failedForward << " of "
        << p.m1 << " | " << s.switches << " |";
    int blends = 0;
    for (const auto& c : s.forward) {
        blends += c.size() > 1 ? 1 : 0;
    }
    out << ' ' << blends << " |";
    return out.str();
}

}  // namespace

void addRetargetMapCommand(CLI::App& app, CliContext& context) {
    auto* command = app.add_subcommand(
        "retarget-map",
        "Map faces for retargeting: switch-penalised or blended selection, manual or short PSO");
    struct Options {
        std::string source;
        std::string target;
        std::vector<std::string> regions;
        bool blended = false;
        double switchPenalty = 0.0;
        int maxComponents = 3;
        Budget budget;
        std::string output;
        std::string compare;
    };
    auto o = std::make_shared<Options>();
    command->add_option("SOURCE", o->source, "Source face (name or file)")->required();
    command->add_option("TARGET", o->target, "Target face (name or file)")->required();
    command->add_option("--region", o->regions, "Region to map (repeat)")->required();
    command->add_flag("--blended", o->blended,
                      "Map each source expression to a non-negative combination (NNLS in the "
                      "fuzzy space) of the target expressions that pass its rejection test");
    command
        ->add_option("--switch-penalty", o->switchPenalty,
                     "Cost (error-point units) of a target parameter other than the one of the "
                     "next lower intensity; 0 is the spec's selection")
        ->capture_default_str()
        ->check(CLI::NonNegativeNumber);
    command->add_option("--components", o->maxComponents, "Most components of a blend")
        ->capture_default_str()
        ->check(CLI::Range(1, 16));
    command->add_option("--particles", o->budget.particles, "PSO particles per swarm")
        ->capture_default_str()
        ->check(CLI::Range(2, 10000));
    command
        ->add_option("--iterations", o->budget.iterations,
                     "PSO iterations (0: the manual parameters)")
        ->capture_default_str()
        ->check(CLI::Range(0, 100000));
    command->add_option("--swarms", o->budget.swarms, "Independent swarms")
        ->capture_default_str()
        ->check(CLI::Range(1, 1000));
    command->add_option("--seed", o->budget.seed, "PSO seed")->capture_default_str();
    command->add_option("-o,--output", o->output, "Write the facemap.mapping-table");
    command->add_option("--compare", o->compare,
                        "Map every region one-to-one, with --switch-penalty (1 if 0) and "
                        "blended, with the manual parameters and the PSO budget; write Markdown");
    command->callback([&context, o] {
        context.run([&] {
            const MappingPair pair = loadMappingPair(context, o->source, o->target);
            std::vector<fec::RegionProblem> problems;
            for (const std::string& region : o->regions) {
                problems.push_back(makeRegionProblem(pair, region));
            }
            retarget::SelectionOptions chosen;
            chosen.blended = o->blended;
            chosen.switchPenalty = o->switchPenalty;
            chosen.maxComponents = o->maxComponents;
            if (!o->compare.empty()) {
                std::ostringstream md;
                md << "| region | selection | parameters | fitness | mean error / std | "
                      "restored | unique | failed | table switches | blends |\n"
                      "|---|---|---|---|---|---|---|---|---|---|\n";
                retarget::SelectionOptions penalised;
                penalised.switchPenalty = o->switchPenalty > 0.0 ? o->switchPenalty : 1.0;
                retarget::SelectionOptions blended;
                blended.blended = true;
                blended.maxComponents = o->maxComponents;
                const std::vector<std::pair<std::string, retarget::SelectionOptions>> modes{
                    {"one-to-one", {}},
                    {"switch penalty " + std::to_string(penalised.switchPenalty).substr(0, 4),
                     penalised},
                    {"blended", blended}};
                for (const fec::RegionProblem& problem : problems) {
                    for (const auto& [name, mode] : modes) {
                        std::vector<Budget> budgets{o->budget};
                        budgets.front().iterations = 0;
                        if (o->budget.iterations > 0) {
                            budgets.push_back(o->budget);
                        }
                        for (const Budget& b : budgets) {
                            const auto position = train(problem, pair, mode, b);
                            const auto s = retarget::selectRegion(problem, pair.sourceSet,
                                                                  pair.targetSet, position, mode);
                            const std::string params =
                                b.iterations == 0 ? "manual"
                                                  : "PSO " + std::to_string(b.particles) + "x" +
                                                        std::to_string(b.iterations) + "x" +
                                                        std::to_string(b.swarms);
                            md << row(problem.regionName(), name, params, s) << "\n";
                            std::cout << row(problem.regionName(), name, params, s) << std::endl;
                        }
                    }
                }
                io::writeFileAtomically(o->compare, md.str());
                std::cout << "wrote " << o->compare << "\n";
            }
            if (!o->output.empty()) {
                fec::MappingTable table;
                table.sourceFace = pair.sourceArgument;
                table.targetFace = pair.targetArgument;
                table.sourceParameters = pair.sourceSet.parameterNames;
                table.targetParameters = pair.targetSet.parameterNames;
                for (const fec::RegionProblem& problem : problems) {
                    const auto position = train(problem, pair, chosen, o->budget);
                    const auto s = retarget::selectRegion(problem, pair.sourceSet, pair.targetSet,
                                                          position, chosen);
                    std::cout << row(problem.regionName(),
                                     chosen.blended ? "blended" : "one-to-one",
                                     o->budget.iterations == 0 ? "manual" : "PSO", s)
                              << "\n";
                    table.regions.push_back(s.mapping);
                }
                table.combined = fec::combineRegions(table.regions, table.targetParameters);
                fec::saveMappingTable(o->output, table);
                std::cout << "wrote " << o->output << "\n";
            }
        });
    });
}

}  // namespace fm::cli
