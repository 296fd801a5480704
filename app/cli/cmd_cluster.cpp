// facemap cluster DATA.csv --radius R [--bounds auto|none|MIN,MAX,...] [--squash S]
//                 [--accept A] [--reject J] [--verbose]
// Subtractive clustering (ALGORITHM.md §5, MATLAB subclust semantics) of the rows of a CSV
// file; prints the centres as CSV.

#include <charconv>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "cli_context.hpp"
#include "facemap/core/error.hpp"
#include "facemap/fec/subclust.hpp"
#include "facemap/io/files.hpp"

namespace fm::cli {
namespace {

std::string_view trim(std::string_view s) {
    while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) {
        s.remove_prefix(1);
    }
    while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) {
        s.remove_suffix(1);
    }
    return s;
}

std::vector<std::string_view> splitFields(std::string_view line) {
    std::vector<std::string_view> fields;
    std::size_t start = 0;
    while (true) {
        const std::size_t comma = line.find(',', start);
        fields.push_back(trim(line.substr(start, comma - start)));
        if (comma == std::string_view::npos) {
            return fields;
        }
        start = comma + 1;
    }
}

bool parseNumber(std::string_view text, double& value) {
    if (!text.empty() && text.front() == '+') {
        text.remove_prefix(1);
    }
    const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
    return error == std::errc() && end == text.data() + text.size() && !text.empty();
}

struct CsvData {
    std::vector<std::string> names;  // from a header line, or x1..xd
    fec::RowMatrix rows;
};

// Numbers separated by commas; blank lines and lines starting with '#' are skipped; a first
// line that is not all numbers is a header.
CsvData readCsv(const std::string& path) {
    const std::string text = io::readFile(path);
    CsvData data;
    std::vector<double> values;
    std::size_t columns = 0;
    std::int64_t lineNumber = 0;
    std::size_t rowCount = 0;
    std::istringstream lines(text);
    std::string line;
    bool first = true;
    while (std::getline(lines, line)) {
        ++lineNumber;
        const std::string_view content = trim(line);
        if (content.empty() || content.front() == '#') {
            continue;
        }
        const std::vector<std::string_view> fields = splitFields(content);
        std::vector<double> row(fields.size());
        std::size_t bad = fields.size();
        for (std::size_t k = 0; k < fields.size() && bad == fields.size(); ++k) {
            if (!parseNumber(fields[k], row[k]) || !std::isfinite(row[k])) {
                bad = k;
            }
        }
        if (bad != fields.size()) {
            if (first) {
                for (std::string_view f : fields) {
                    data.names.emplace_back(f);
                }
                columns = fields.size();
                first = false;
                continue;
            }
            throw Error::atLine(path, lineNumber,
                                "field " + std::to_string(bad + 1) + " ('" +
                                    std::string(fields[bad]) + "') is not a finite number");
        }
        if (columns == 0) {
            columns = fields.size();
        } else if (fields.size() != columns) {
            throw Error::atLine(path, lineNumber,
                                "has " + std::to_string(fields.size()) + " values, expected " +
                                    std::to_string(columns));
        }
        first = false;
        values.insert(values.end(), row.begin(), row.end());
        ++rowCount;
    }
    if (rowCount == 0) {
        throw Error::inFile(path, "holds no data rows");
    }
    if (data.names.empty()) {
        for (std::size_t k = 0; k < columns; ++k) {
            data.names.push_back("x" + std::to_string(k + 1));
        }
    }
    data.rows = Eigen::Map<const fec::RowMatrix>(values.data(), static_cast<Eigen::Index>(rowCount),
                                                 static_cast<Eigen::Index>(columns));
    return data;
}

std::vector<double> parseList(const std::string& text, const std::string& option) {
    std::vector<double> out;
    for (std::string_view field : splitFields(text)) {
        double value = 0.0;
        if (!parseNumber(field, value)) {
            throw Error::atField("command line", option,
                                 "'" + std::string(field) + "' is not a number");
        }
        out.push_back(value);
    }
    return out;
}

// Shortest text that reads back as the same double.
std::string shortest(double x) {
    char buffer[32];
    const auto end = std::to_chars(buffer, buffer + sizeof buffer, x).ptr;
    return std::string(buffer, end);
}

}  // namespace

void addClusterCommand(CLI::App& app, CliContext& context) {
    auto* command = app.add_subcommand(
        "cluster", "Subtractive clustering (MATLAB subclust semantics) of the rows of a CSV file");
    struct Options {
        std::string data;
        std::string radius;
        std::string bounds = "auto";
        double squash = 1.25;
        double accept = 0.5;
        double reject = 0.15;
        bool verbose = false;
    };
    auto o = std::make_shared<Options>();
    command->add_option("DATA", o->data, "CSV file: one point per line (an optional header)")
        ->required();
    command
        ->add_option("--radius", o->radius,
                     "Radius in normalised units: one value, or one per column (R1,R2,...)")
        ->required();
    command
        ->add_option("--bounds", o->bounds,
                     "auto (column min/max), none (no normalisation), or MIN,MAX for every "
                     "column or MIN1,MAX1,MIN2,MAX2,... per column")
        ->capture_default_str();
    command->add_option("--squash", o->squash, "Squash factor")->capture_default_str();
    command->add_option("--accept", o->accept, "Accept ratio")->capture_default_str();
    command->add_option("--reject", o->reject, "Reject ratio")->capture_default_str();
    command->add_flag("--verbose", o->verbose,
                      "Add each centre's potential when accepted and its ratio to the first");
    command->footer(
        "Prints one CSV line per centre, in the order found: its 1-based data row and its "
        "values, exactly as in the file.");
    command->callback([&context, o] {
        context.run([&] {
            const CsvData data = readCsv(o->data);
            const int dims = static_cast<int>(data.rows.cols());
            fec::SubclustOptions options;
            const std::vector<double> radius = parseList(o->radius, "--radius");
            options.radius = Eigen::Map<const Eigen::VectorXd>(
                radius.data(), static_cast<Eigen::Index>(radius.size()));
            if (o->bounds == "auto") {
                options.bounds = fec::ClusterBounds::Auto;
            } else if (o->bounds == "none") {
                options.bounds = fec::ClusterBounds::None;
            } else {
                const std::vector<double> b = parseList(o->bounds, "--bounds");
                options.bounds = fec::ClusterBounds::Explicit;
                options.minimum.resize(dims);
                options.maximum.resize(dims);
                if (b.size() == 2) {
                    options.minimum.setConstant(b[0]);
                    options.maximum.setConstant(b[1]);
                } else if (b.size() == static_cast<std::size_t>(2 * dims)) {
                    for (int k = 0; k < dims; ++k) {
                        options.minimum[k] = b[static_cast<std::size_t>(2 * k)];
                        options.maximum[k] = b[static_cast<std::size_t>(2 * k + 1)];
                    }
                } else {
                    throw Error::atField("command line", "--bounds",
                                         "needs auto, none, MIN,MAX or " +
                                             std::to_string(2 * dims) + " values for " +
                                             std::to_string(dims) + " columns");
                }
            }
            options.shape = {o->squash, o->accept, o->reject};
            const fec::SubclustResult result = fec::subtractiveClustering(data.rows, options);
            const bool verbose = o->verbose || context.verbose;
            std::cout << "row";
            for (const std::string& name : data.names) {
                std::cout << ',' << name;
            }
            std::cout << (verbose ? ",potential,ratio\n" : "\n");
            for (std::size_t c = 0; c < result.centreRows.size(); ++c) {
                std::cout << result.centreRows[c] + 1;
                for (int k = 0; k < dims; ++k) {
                    std::cout << ',' << shortest(result.centres(static_cast<Eigen::Index>(c), k));
                }
                if (verbose) {
                    std::cout << ',' << shortest(result.acceptedPotentials[c]) << ','
                              << shortest(result.acceptedPotentials[c] /
                                          result.acceptedPotentials[0]);
                }
                std::cout << '\n';
            }
        });
    });
}

}  // namespace fm::cli
