#include "facemap/pipeline/export_report.hpp"

#include <mutex>

namespace fm::pipeline {
namespace {

std::mutex& writerMutex() {
    static std::mutex mutex;
    return mutex;
}
ExportReportWriter& writerSlot() {
    static ExportReportWriter writer;
    return writer;
}

}  // namespace

void setExportReportWriter(ExportReportWriter writer) {
    std::lock_guard lock(writerMutex());
    writerSlot() = std::move(writer);
}

ExportReportWriter exportReportWriter() {
    std::lock_guard lock(writerMutex());
    return writerSlot();
}

}  // namespace fm::pipeline
