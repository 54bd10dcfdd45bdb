#include "frame_files.h"

#include <cctype>
#include <filesystem>

#include "commands.h"

namespace viscache::cli {

namespace {

/// Where the %...d is: [begin, end) of the pattern, and its width (0: none).
struct Field {
    size_t begin = std::string::npos, end = 0;
    int width = 0;
    bool zeros = false;
};

Field findField(const std::string& pattern) {
    Field field;
    for (size_t i = 0; i < pattern.size(); ++i) {
        if (pattern[i] != '%') continue;
        size_t j = i + 1;
        while (j < pattern.size() && std::isdigit(static_cast<unsigned char>(pattern[j]))) ++j;
        if (j >= pattern.size() || pattern[j] != 'd' || field.begin != std::string::npos)
            throw UsageError(
                "--frames-out " + pattern +
                ": expected exactly one %d (or %04d) for the frame number and no other %");
        const std::string digits = pattern.substr(i + 1, j - i - 1);
        if (digits.size() > 2)
            throw UsageError("--frames-out " + pattern + ": a width of at most 99");
        field = {i, j + 1, digits.empty() ? 0 : std::stoi(digits),
                 !digits.empty() && digits[0] == '0'};
        i = j;
    }
    if (field.begin == std::string::npos)
        throw UsageError("--frames-out " + pattern + ": expected a %d for the frame number");
    return field;
}

}  // namespace

void checkFramePattern(const std::string& pattern) {
    findField(pattern);
    const std::string ext = std::filesystem::path(pattern).extension().string();
    if (ext != ".exr" && ext != ".png")
        throw UsageError("--frames-out " + pattern +
                         ": expected a file name ending in .exr or .png");
}

std::string frameFileName(const std::string& pattern, int frame) {
    const Field f = findField(pattern);
    std::string number = std::to_string(frame);
    if (int(number.size()) < f.width)
        number.insert(0, size_t(f.width) - number.size(), f.zeros ? '0' : ' ');
    return pattern.substr(0, f.begin) + number + pattern.substr(f.end);
}

}  // namespace viscache::cli
