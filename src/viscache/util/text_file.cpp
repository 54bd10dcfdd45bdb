#include "viscache/util/text_file.h"

#include <filesystem>
#include <fstream>
#include <sstream>

namespace viscache {

std::string readTextFile(const std::string& path, const std::string& kind,
                         const SourceLocation* referencedFrom) {
    const SourceLocation self{path, 0, 0};
    const SourceLocation& where = referencedFrom ? *referencedFrom : self;
    const std::string subject = referencedFrom ? path + " " : std::string();
    std::error_code ec;
    if (std::filesystem::is_directory(path, ec))
        throw Error(where, subject + "is a directory, not a " + kind);
    std::ifstream in(path, std::ios::binary);
    if (!in) throw MissingFileError(where, path);
    std::ostringstream text;
    text << in.rdbuf();
    if (in.bad()) throw Error(where, "cannot read " + (referencedFrom ? path : "the file"));
    return text.str();
}

}  // namespace viscache
