#pragma once
// Every file and folder under a folder, relative and sorted: what a run must leave as it was.

#include <QDir>
#include <QDirIterator>
#include <QStringList>

namespace fm::test {

inline QStringList filesUnder(const QString& folder) {
    QStringList files;
    QDirIterator it(folder, QDir::Files | QDir::Dirs | QDir::NoDotAndDotDot,
                    QDirIterator::Subdirectories);
    while (it.hasNext()) {
        files << QDir(folder).relativeFilePath(it.next());
    }
    files.sort();
    return files;
}

}  // namespace fm::test
