#include "IO/AtomicFile.h"

#include <fstream>
#include <stdexcept>
#include <system_error>

namespace janssen {

std::filesystem::path temporaryPathFor(const std::filesystem::path& path) {
    std::filesystem::path temporary = path;
    temporary += ".tmp";
    return temporary;
}

void replaceFile(const std::filesystem::path& temporary, const std::filesystem::path& path) {
    std::error_code error;
    std::filesystem::rename(temporary, path, error);
    if (error) {
        throw std::runtime_error("cannot rename '" + temporary.string() + "' to '" + path.string() +
                                 "': " + error.message());
    }
}

void writeFileAtomically(const std::filesystem::path& path, const std::string& content) {
    const std::filesystem::path temporary = temporaryPathFor(path);
    {
        std::ofstream file(temporary, std::ios::binary | std::ios::trunc);
        file << content;
        file.close();
        if (!file) {
            throw std::runtime_error("cannot write '" + temporary.string() + "'");
        }
    }
    replaceFile(temporary, path);
}

} // namespace janssen
