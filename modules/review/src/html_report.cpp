#include "facemap/review/html_report.hpp"

#include <cstdio>
#include <sstream>

#include "facemap/io/files.hpp"
#include "facemap/review/review_data.hpp"

namespace fm::review {
namespace {

std::string fixed(double value, int digits = 3) {
    char buffer[48];
    std::snprintf(buffer, sizeof buffer, "%.*f", digits, value);
    return buffer;
}

void imageFigures(std::ostringstream& html, const std::vector<ReportImage>& images) {
    html << "<div class=\"images\">\n";
    for (const ReportImage& image : images) {
        html << "<figure><img src=\"" << escapeHtml(image.file) << "\" alt=\""
             << escapeHtml(image.caption) << "\"><figcaption>" << escapeHtml(image.caption)
             << "</figcaption></figure>\n";
    }
    html << "</div>\n";
}

std::string partsCells(const std::optional<fec::FitnessParts>& parts) {
    if (!parts) {
        return "<td colspan=\"4\">not mapped</td>";
    }
    return "<td class=\"num\">" + fixed(parts->fitness) + "</td><td class=\"num\">" +
           std::to_string(parts->nRestored) + " of " + std::to_string(parts->m1) +
           "</td><td class=\"num\">" + std::to_string(parts->m2) + " of " +
           std::to_string(parts->nEb) + "</td><td class=\"num\">" +
           std::to_string(parts->failedForward) + "</td>";
}

std::string targetCell(bool listed, const std::optional<fec::ExpressionRef>& target) {
    if (!listed) {
        return "(not in this run)";
    }
    return target ? describeExpression(*target) : "failed";
}

void comparisonSection(std::ostringstream& html, const ReportComparison& comparison) {
    html << "<h2 id=\"compare\">Side by side with " << escapeHtml(comparison.caption)
         << "</h2>\n<p>This run's targets beside the other run's for the same source "
            "expressions; rows where they differ are highlighted.</p>\n";
    for (std::size_t r = 0; r < comparison.regions.size(); ++r) {
        const RegionPairComparison& region = comparison.regions[r];
        html << "<h3>" << escapeHtml(region.region) << ": " << region.differing() << " of "
             << region.rows.size() << " rows differ</h3>\n";
        html << "<table class=\"compare-numbers\"><tr><th>Run</th><th>Fitness</th>"
             << "<th>Restored</th><th>Unique targets</th><th>Failed forward</th></tr>\n"
             << "<tr><td>this run</td>" << partsCells(region.first) << "</tr>\n"
             << "<tr><td>" << escapeHtml(comparison.caption) << "</td>" << partsCells(region.second)
             << "</tr>\n</table>\n";
        html << "<table class=\"compare\" data-region=\"" << escapeHtml(region.region)
             << "\">\n<tr><th>Source</th><th>This run</th><th>Other run</th><th>Source | this | "
                "other</th></tr>\n";
        const std::vector<std::string>* images =
            r < comparison.rowImages.size() ? &comparison.rowImages[r] : nullptr;
        for (std::size_t k = 0; k < region.rows.size(); ++k) {
            const PairComparisonRow& row = region.rows[k];
            html << "<tr" << (row.differs ? " class=\"differs\"" : "") << "><td>"
                 << escapeHtml(row.source.label) << "</td><td>"
                 << escapeHtml(targetCell(row.inFirst, row.first)) << "</td><td>"
                 << escapeHtml(targetCell(row.inSecond, row.second)) << "</td><td>";
            if (images != nullptr && k < images->size() && !(*images)[k].empty()) {
                html << "<img src=\"" << escapeHtml((*images)[k]) << "\" alt=\""
                     << escapeHtml(row.source.label) << "\">";
            }
            html << "</td></tr>\n";
        }
        html << "</table>\n";
    }
}

}  // namespace

std::string escapeHtml(const std::string& text) {
    std::string out;
    out.reserve(text.size());
    for (char c : text) {
        switch (c) {
            case '&':
                out += "&amp;";
                break;
            case '<':
                out += "&lt;";
                break;
            case '>':
                out += "&gt;";
                break;
            case '"':
                out += "&quot;";
                break;
            case '\'':
                out += "&#39;";
                break;
            default:
                out += c;
        }
    }
    return out;
}

std::string htmlReport(const fec::MappingTable& table, const ReportContent& content) {
    std::ostringstream html;
    const std::string title = escapeHtml(content.title);
    html << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>"
         << title << "</title>\n<style>\n"
         << "body{font-family:sans-serif;margin:2em;color:#222}"
         << "table{border-collapse:collapse;margin:0.5em 0 1.5em}"
         << "th,td{border:1px solid #bbb;padding:3px 8px;text-align:left}"
         << "th{background:#eee}td.num{text-align:right}"
         << "tr.override td{background:#fff3c4}tr.failed td{color:#a00}"
         << "tr.differs td{background:#ffd9d0}"
         << ".images{display:flex;flex-wrap:wrap;gap:8px}"
         << "figure{margin:0}figcaption{font-size:85%;text-align:center}"
         << "img{max-width:100%}\n</style>\n</head>\n<body>\n";
    html << "<h1>" << title << "</h1>\n";
    html << "<p>Source face <b>" << escapeHtml(table.sourceFace) << "</b> ("
         << table.sourceParameters.size() << " parameters), target face <b>"
         << escapeHtml(table.targetFace) << "</b> (" << table.targetParameters.size()
         << " parameters).";
    if (!content.parametersOrigin.empty()) {
        html << " Mapping parameters: " << escapeHtml(content.parametersOrigin) << ".";
    }
    html << "</p>\n";
    if (!content.note.empty()) {
        html << "<p class=\"note\">" << escapeHtml(content.note) << "</p>\n";
    }
    if (!content.files.empty()) {
        html << "<p>Files:";
        for (const std::string& file : content.files) {
            html << " <a href=\"" << escapeHtml(file) << "\">" << escapeHtml(file) << "</a>";
        }
        html << "</p>\n";
    }

    html << "<h2>Regions</h2>\n<table id=\"regions\">\n<tr><th>Region</th><th>Fitness</th>"
         << "<th>fit_map</th><th>fit_restored</th><th>fit_lost</th><th>Restored</th>"
         << "<th>Unique targets</th><th>Failed forward</th><th>Failed backward</th></tr>\n";
    for (const fec::RegionMapping& region : table.regions) {
        const fec::FitnessParts& p = region.parts;
        html << "<tr><td>" << escapeHtml(region.region) << "</td><td class=\"num\">"
             << fixed(p.fitness) << "</td><td class=\"num\">" << fixed(p.fitMap)
             << "</td><td class=\"num\">" << fixed(p.fitRestored) << "</td><td class=\"num\">"
             << fixed(p.fitLost) << "</td><td class=\"num\">" << p.nRestored << " of " << p.m1
             << "</td><td class=\"num\">" << p.m2 << " of " << p.nEb << "</td><td class=\"num\">"
             << p.failedForward << "</td><td class=\"num\">" << p.failedBackward << "</td></tr>\n";
    }
    html << "</table>\n";

    if (!content.charts.empty()) {
        html << "<h2>Fitness</h2>\n";
        imageFigures(html, content.charts);
    }

    for (const RegionPairs& pairs : regionPairs(table)) {
        html << "<h2>Region " << escapeHtml(pairs.region) << "</h2>\n";
        for (const ReportRegionImages& images : content.regionImages) {
            if (images.region == pairs.region) {
                imageFigures(html, images.images);
            }
        }
        html << "<table class=\"pairs\" data-region=\"" << escapeHtml(pairs.region)
             << "\">\n<tr><th>Source</th><th>Target</th><th>Restored</th></tr>\n";
        for (std::size_t k = 0; k < pairs.mapped.size(); ++k) {
            const fec::MappingPair& pair = pairs.mapped[k];
            html << "<tr><td>" << escapeHtml(pair.source.label) << "</td><td>"
                 << escapeHtml(describeExpression(*pair.target)) << "</td><td>"
                 << (pairs.restored[k] ? "yes" : "no") << "</td></tr>\n";
        }
        for (const fec::ExpressionRef& failed : pairs.failed) {
            html << "<tr class=\"failed\"><td>" << escapeHtml(failed.label)
                 << "</td><td>failed</td><td></td></tr>\n";
        }
        html << "</table>\n";
        if (!pairs.failedBackward.empty()) {
            html << "<p>Target expressions with no backward mapping:";
            for (const fec::ExpressionRef& failed : pairs.failedBackward) {
                html << " " << escapeHtml(failed.label);
            }
            html << "</p>\n";
        }
    }

    html << "<h2>Combined lookup table</h2>\n";
    if (!content.overrides.empty()) {
        html << "<p>" << content.overrides.size()
             << " row(s) overridden by the supervisor (highlighted).</p>\n";
    }
    html << "<table id=\"combined\">\n<tr><th>Source expression</th><th>Target parameters</th>"
         << "<th>Regions</th></tr>\n";
    for (const fec::CombinedMapping& row : table.combined) {
        const bool overridden = row.regions.size() == 1 && row.regions[0] == "override";
        std::string regions;
        for (const std::string& region : row.regions) {
            regions += (regions.empty() ? "" : ", ") + region;
        }
        html << "<tr"
             << (overridden                                  ? " class=\"override\""
                 : row.target.empty() && row.regions.empty() ? " class=\"failed\""
                                                             : "")
             << "><td>" << escapeHtml(row.source.label) << "</td><td>"
             << escapeHtml(row.target.empty() ? "(no mapping)" : describeValues(row.target))
             << "</td><td>" << escapeHtml(regions) << "</td></tr>\n";
    }
    html << "</table>\n";
    if (content.comparison) {
        comparisonSection(html, *content.comparison);
    }
    html << "</body>\n</html>\n";
    return html.str();
}

void writeHtmlReport(const std::filesystem::path& path, const fec::MappingTable& table,
                     const ReportContent& content) {
    io::writeFileAtomically(path, htmlReport(table, content));
}

}  // namespace fm::review
