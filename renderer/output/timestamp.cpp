#include "output/timestamp.h"
#include <ctime>

namespace spbpm {
namespace {

std::string now(bool utc) {
    const std::time_t t = std::time(nullptr);
    std::tm parts{};
    if (utc) gmtime_r(&t, &parts);
    else localtime_r(&t, &parts);
    char text[32];
    std::strftime(text, sizeof text, utc ? "%Y-%m-%dT%H:%M:%SZ" : "%Y-%m-%dT%H:%M:%S", &parts);
    return text;
}

}  // namespace

std::string utcNow() { return now(true); }
std::string localTimeNow() { return now(false); }

}  // namespace spbpm
