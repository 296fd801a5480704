// facemap map SOURCE TARGET --region NAME [--region NAME ...] [--params P.json]
//             [--criterion angle|neutral] [-o table.json] [--csv table.csv] [--json]
//             [--explain DIR] [--source-regions R.json] [--target-regions R.json]
//             [--source-set S.json] [--target-set T.json]
// One reflexive mapping per region (ALGORITHM.md §3-§6): prints the fitness and its parts,
// writes the mapping table.

#include <charconv>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "cli_context.hpp"
#include "facemap/core/error.hpp"
#include "facemap/fec/mapping_table.hpp"
#include "facemap/fec/mapping_table_io.hpp"
#include "facemap/fec/region_problem.hpp"
#include "facemap/io/documents.hpp"
#include "facemap/io/files.hpp"

namespace fm::cli {
namespace {

struct MapOptions {
    std::string source;
    std::string target;
    std::vector<std::string> regions;
    std::string parameters;
    std::string criterion;
    std::string distanceNormalisation;
    std::string fitMapFailed;
    std::string addedMovement;
    std::vector<double> intensities{0.25, 0.5, 0.75, 1.0};
    std::string output;
    std::string csv;
    bool json = false;
    std::string explain;
    std::string sourceRegions;
    std::string targetRegions;
    std::string sourceSet;
    std::string targetSet;
};

// A face's expression set and region labels, from a shipped face or file and/or documents.
struct Side {
    std::string name;
    ExpressionSet set;
    RegionSet regions;
};

Side loadSide(CliContext& context, const std::string& face, const std::string& setFile,
              const std::string& regionsFile, const std::vector<double>& intensities,
              const char* role) {
    Side side;
    std::optional<LoadedFace> loaded;
    if (face != "-" && (setFile.empty() || regionsFile.empty())) {
        loaded = context.plugins().loadFace(face);
    }
    if (!setFile.empty()) {
        side.set = io::loadExpressionSet(setFile);
    } else if (loaded) {
        ExtractionOptions extraction;
        extraction.intensities = intensities;
        side.set = extractExpressions(*loaded->model, extraction);
    } else {
        throw Error(std::string("the ") + role + " face '-' needs --" + role + "-set");
    }
    if (!regionsFile.empty()) {
        side.regions = io::loadRegions(regionsFile);
    } else if (loaded && loaded->regions) {
        side.regions = *loaded->regions;
    } else {
        throw Error(std::string("the ") + role + " face '" + face +
                    "' has no region labels: give --" + role + "-regions");
    }
    side.name = !side.set.faceName.empty() ? side.set.faceName
                                           : (loaded ? loaded->model->name : std::string(role));
    if (side.regions.vertexCount > 0 && side.regions.vertexCount != side.set.vertexCount()) {
        throw Error(std::string("the ") + role + " region labels are for " +
                    std::to_string(side.regions.vertexCount) + " vertices, the face has " +
                    std::to_string(side.set.vertexCount()));
    }
    return side;
}

const Region& regionOf(const Side& side, const std::string& name, const char* role) {
    if (const Region* found = side.regions.find(name)) {
        return *found;
    }
    std::string names;
    for (const Region& r : side.regions.regions) {
        names += (names.empty() ? "" : ", ") + r.name;
    }
    throw Error(std::string("the ") + role + " face '" + side.name + "' has no region '" + name +
                "' (it has: " + names + ")");
}

std::string pairText(const fec::MappingPair& pair) {
    return pair.source.label + " -> " + (pair.target ? pair.target->label : "failed");
}

void printRegion(const fec::RegionMapping& m, const fec::RegionProblem& problem,
                 const fec::RegionEvaluation& evaluation, const std::string& source,
                 const std::string& target) {
    const fec::FitnessParts& p = m.parts;
    std::cout << std::setprecision(6);
    std::cout << "region " << m.region << " (criterion " << fec::toString(m.criterion)
              << "): " << source << " -> " << target << "\n";
    std::cout << "  source: " << problem.source().activeVertices.size() << " active of "
              << problem.source().labelledVertices << " labelled vertices, "
              << problem.source().expressions.size() << " expressions (tau "
              << problem.source().noiseThreshold << ")\n";
    std::cout << "  target: " << problem.target().activeVertices.size() << " active of "
              << problem.target().labelledVertices << " labelled vertices, "
              << problem.target().expressions.size() << " expressions (tau "
              << problem.target().noiseThreshold << ")\n";
    std::cout << "  fitness " << p.fitness << " = fit_map " << p.fitMap << " + fit_restored "
              << p.fitRestored << " + 2 x fit_lost " << p.fitLost
              << "  (fit_lost >= " << p.fitLostLowerBound << ")\n";
    std::cout << "  M1 " << p.m1 << ", M2 " << p.m2 << ", N_restored " << p.nRestored << ", N_eb "
              << p.nEb << "\n";
    std::cout << "  per-vertex error: mean " << p.vertexErrorMean << ", std " << p.vertexErrorStd
              << "\n";
    std::cout << "  unique mappings: " << p.m2 << " of " << p.nEb << "\n";
    std::cout << "  mapped: " << p.m1 - p.failedForward << " of " << p.m1 << " forward, "
              << p.nEb - p.failedBackward << " of " << p.nEb << " backward\n";
    std::cout << "  failed source expressions (" << p.failedForward << "):";
    int shown = 0;
    for (const fec::MappingPair& pair : m.forward) {
        if (!pair.target) {
            std::cout << (shown++ % 8 == 0 ? "\n    " : ", ") << pair.source.label;
        }
    }
    std::cout << (shown == 0 ? " none\n" : "\n");
    std::cout << "  forward -> backward:\n";
    for (std::size_t j = 0; j < m.forward.size(); ++j) {
        std::cout << "    " << pairText(m.forward[j]);
        const int back = evaluation.reconstructed[j];
        if (m.forward[j].target) {
            std::cout << " -> "
                      << (back >= 0
                              ? problem.source().expressionLabels[static_cast<std::size_t>(back)]
                              : std::string("failed"))
                      << (back == static_cast<int>(j) ? "  (restored)" : "");
        }
        std::cout << "\n";
    }
}

// Shortest text that reads back as the same double.
std::string shortest(double x) {
    char buffer[32];
    const auto end = std::to_chars(buffer, buffer + sizeof buffer, x).ptr;
    return std::string(buffer, end);
}

// --explain: the intermediate matrices of one direction as CSV files.
void writeExplanation(const std::filesystem::path& dir, const std::string& stem,
                      const fec::DirectionExplanation& x, const fec::FaceRegionSummary& from,
                      const fec::FaceRegionSummary& to) {
    auto open = [] { return std::ostringstream(); };
    auto write = [&](const std::string& name, const std::ostringstream& text) {
        io::writeFileAtomically(dir / (stem + "_" + name + ".csv"), text.str());
    };
    auto descriptors = [&](const fec::RowMatrix& s, const fec::FaceRegionSummary& face) {
        std::ostringstream out = open();
        out << "vertex";
        for (std::string_view n : fec::kMembershipNames) {
            out << ',' << n;
        }
        out << '\n';
        for (Eigen::Index i = 0; i < s.rows(); ++i) {
            out << face.activeVertices[static_cast<std::size_t>(i)];
            for (Eigen::Index k = 0; k < s.cols(); ++k) {
                out << ',' << shortest(s(i, k));
            }
            out << '\n';
        }
        return out;
    };
    write("s_source", descriptors(x.sourceDescriptors, from));
    write("s_target", descriptors(x.targetDescriptors, to));
    {
        const fec::FaceRegionSummary& face = x.clusteredTarget ? to : from;
        std::ostringstream out = open();
        out << "centre,face,vertex";
        for (std::string_view n : fec::kMembershipNames) {
            out << ",v_" << n;
        }
        out << '\n';
        for (std::size_t c = 0; c < x.centreRows.size(); ++c) {
            out << c << ',' << (x.clusteredTarget ? "target" : "source") << ','
                << face.activeVertices[static_cast<std::size_t>(x.centreRows[c])];
            for (Eigen::Index k = 0; k < x.centres.cols(); ++k) {
                out << ',' << shortest(x.centres(static_cast<Eigen::Index>(c), k));
            }
            out << '\n';
        }
        write("centres", out);
    }
    auto weights = [&](const fec::RowMatrix& w, const fec::FaceRegionSummary& face) {
        std::ostringstream out = open();
        out << "vertex";
        for (Eigen::Index c = 0; c < w.cols(); ++c) {
            out << ",c" << c;
        }
        out << '\n';
        for (Eigen::Index i = 0; i < w.rows(); ++i) {
            out << face.activeVertices[static_cast<std::size_t>(i)];
            for (Eigen::Index c = 0; c < w.cols(); ++c) {
                out << ',' << shortest(w(i, c));
            }
            out << '\n';
        }
        return out;
    };
    write("W_source", weights(x.sourceWeights, from));
    write("W_target", weights(x.targetWeights, to));
    std::ostringstream out = open();
    out << "source,target,A,M,A_added,rejection_bound,passed,cluster,is_centre,chosen\n";
    for (std::size_t a = 0; a < x.selections.size(); ++a) {
        const auto& sel = x.selections[a];
        for (Eigen::Index b = 0; b < sel.errorPoints.rows(); ++b) {
            const bool centre =
                std::find(sel.centreRows.begin(), sel.centreRows.end(), b) != sel.centreRows.end();
            out << from.expressionLabels[a] << ','
                << to.expressionLabels[static_cast<std::size_t>(b)] << ','
                << shortest(sel.errorPoints(b, 0)) << ',' << shortest(sel.errorPoints(b, 1)) << ','
                << shortest(sel.addedMovement[b]) << ',' << shortest(sel.rejectionBound[b]) << ','
                << (sel.passed[static_cast<std::size_t>(b)] ? 1 : 0) << ','
                << sel.cluster[static_cast<std::size_t>(b)] << ',' << (centre ? 1 : 0) << ','
                << (sel.chosenRow == b ? 1 : 0) << '\n';
        }
    }
    write("epts", out);
}

const char* const kExplainReadme =
    "Intermediate matrices of facemap map --explain (ALGORITHM.md sections 3-4), per region\n"
    "and direction (forward: source -> target; backward: target -> source; in a backward\n"
    "file 'source' is the direction's source, i.e. the target face).\n"
    "  *_s_source.csv, *_s_target.csv  s_i: 6 static memberships and the union over the\n"
    "                                  expressions of the 11 movement memberships, per\n"
    "                                  active vertex (face vertex id)\n"
    "  *_centres.csv                    static cluster centres: weighted descriptors v_i\n"
    "                                  of the clustered face's vertices, in the order found\n"
    "  *_W_source.csv, *_W_target.csv  W_a and W_b, one column per centre\n"
    "  *_epts.csv                       EPTS of every source expression: (A, M) / C per\n"
    "                                  target expression, A_added, the rejection bound\n"
    "                                  (angle: fails if A_added > bound; neutral: fails if\n"
    "                                  A + M >= bound), passed, dynamic cluster, whether the\n"
    "                                  row is a cluster centre, and the chosen row\n";

}  // namespace

void addMapCommand(CLI::App& app, CliContext& context) {
    auto* command = app.add_subcommand(
        "map", "Reflexive mapping of regions of two faces: fitness, its parts, the lookup table");
    auto o = std::make_shared<MapOptions>();
    command->add_option("SOURCE", o->source, "Source: shipped face name or face file ('-': none)")
        ->required();
    command->add_option("TARGET", o->target, "Target: shipped face name or face file ('-': none)")
        ->required();
    command->add_option("--region", o->regions, "Region name (repeat for several)")->required();
    command->add_option("--params", o->parameters,
                        "facemap.mapping-parameters or facemap.mapping-table JSON (default: the "
                        "manual parameter set)");
    command
        ->add_option("--criterion", o->criterion,
                     "Rejection criterion for every region: angle or neutral (default: "
                     "neutral for mouth, angle otherwise)")
        ->check(CLI::IsMember({"angle", "neutral"}));
    command->add_option("--distance-normalisation", o->distanceNormalisation, "vertex or region")
        ->check(CLI::IsMember({"vertex", "region"}));
    command->add_option("--fit-map-failed", o->fitMapFailed, "neutral or skip")
        ->check(CLI::IsMember({"neutral", "skip"}));
    command
        ->add_option("--added-movement", o->addedMovement,
                     "A_added of the angle criterion: target-adds (default) or literal")
        ->check(CLI::IsMember({"target-adds", "literal"}));
    command->add_option("--intensities", o->intensities, "Extraction intensities")
        ->capture_default_str();
    command->add_option("-o,--output", o->output, "Write the facemap.mapping-table JSON");
    command->add_option("--csv", o->csv, "Write the mapping table as CSV");
    command->add_flag("--json", o->json, "Print the mapping table JSON instead of text");
    command->add_option("--explain", o->explain,
                        "Write the intermediate matrices (s_i, centres, W, EPTS, clusters, "
                        "rejections) as CSV files into this folder");
    command->add_option("--source-regions", o->sourceRegions, "Region labels of the source");
    command->add_option("--target-regions", o->targetRegions, "Region labels of the target");
    command->add_option("--source-set", o->sourceSet, "Expression-set JSON of the source");
    command->add_option("--target-set", o->targetSet, "Expression-set JSON of the target");
    command->callback([&context, o] {
        context.run([&] {
            const Side source = loadSide(context, o->source, o->sourceSet, o->sourceRegions,
                                         o->intensities, "source");
            const Side target = loadSide(context, o->target, o->targetSet, o->targetRegions,
                                         o->intensities, "target");
            fec::MappingOptions options;
            if (!o->criterion.empty()) {
                const fec::RejectionCriterion criterion =
                    fec::rejectionCriterionFromString(o->criterion, "--criterion");
                for (const std::string& region : o->regions) {
                    options.regionCriteria[region] = criterion;
                }
            }
            if (!o->distanceNormalisation.empty()) {
                options.distanceNormalisation = fec::distanceNormalisationFromString(
                    o->distanceNormalisation, "--distance-normalisation");
            }
            if (!o->fitMapFailed.empty()) {
                options.fitMapFailed =
                    fec::failedMappingCostFromString(o->fitMapFailed, "--fit-map-failed");
            }
            if (!o->addedMovement.empty()) {
                options.addedMovement =
                    fec::addedMovementFromString(o->addedMovement, "--added-movement");
            }
            fec::MappingTable table;
            table.sourceFace = source.name;
            table.targetFace = target.name;
            table.sourceParameters = source.set.parameterNames;
            table.targetParameters = target.set.parameterNames;
            table.options = options;
            if (!o->explain.empty()) {
                std::filesystem::create_directories(o->explain);
                io::writeFileAtomically(std::filesystem::path(o->explain) / "README.txt",
                                        kExplainReadme);
            }
            nlohmann::json printed = nlohmann::json::array();
            for (const std::string& name : o->regions) {
                const Region& sourceRegion = regionOf(source, name, "source");
                const Region& targetRegion = regionOf(target, name, "target");
                const fec::RegionProblem problem(source.set, sourceRegion, target.set, targetRegion,
                                                 options);
                const fec::MappingParameters parameters =
                    o->parameters.empty() ? fec::MappingParameters::manualDefaults()
                                          : fec::loadMappingParameters(
                                                o->parameters, o->regions.size() > 1 ? name : "");
                const auto position = parameters.position();
                const fec::RegionEvaluation evaluation =
                    problem.evaluate(position, !o->explain.empty());
                fec::RegionMapping mapping = fec::describeRegion(problem, parameters, evaluation);
                if (!o->json) {
                    printRegion(mapping, problem, evaluation, source.name, target.name);
                }
                if (!o->explain.empty()) {
                    writeExplanation(o->explain, name + "_forward", *evaluation.forwardExplanation,
                                     problem.source(), problem.target());
                    writeExplanation(o->explain, name + "_backward",
                                     *evaluation.backwardExplanation, problem.target(),
                                     problem.source());
                }
                table.regions.push_back(std::move(mapping));
            }
            table.combined = fec::combineRegions(table.regions, table.targetParameters);
            if (o->json) {
                nlohmann::json document = fec::mappingTableToJson(table);
                document["format"] = fec::kMappingTableDocument.format;
                document["version"] = fec::kMappingTableDocument.version;
                std::cout << document.dump(1) << "\n";
            } else if (table.regions.size() > 1) {
                std::cout << "combined whole-face table: " << table.combined.size()
                          << " source expressions\n";
            }
            if (!o->output.empty()) {
                fec::saveMappingTable(o->output, table);
            }
            if (!o->csv.empty()) {
                fec::saveMappingTableCsv(o->csv, table);
            }
        });
    });
}

}  // namespace fm::cli
