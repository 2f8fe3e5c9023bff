// docs/protocol.md's parameter table must say what the firmware's parameter table says.
#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "pscontrol/param_table.hpp"

using namespace pscontrol;

namespace {
std::vector<std::string> cells(const std::string& row) {
    std::vector<std::string> out;
    std::stringstream s(row);
    std::string c;
    std::getline(s, c, '|');  // before the first bar
    while (std::getline(s, c, '|')) {
        const auto a = c.find_first_not_of(' '), b = c.find_last_not_of(' ');
        out.push_back(a == std::string::npos ? "" : c.substr(a, b - a + 1));
    }
    if (!out.empty() && out.back().empty()) out.pop_back();
    return out;
}
}  // namespace

TEST(ProtocolDoc, ParameterTableMatchesTheFirmware) {
    std::ifstream f(std::string(PSC_SOURCE_DIR) + "/docs/protocol.md");
    ASSERT_TRUE(f) << "docs/protocol.md";
    std::map<std::string, std::vector<std::string>> rows;
    bool in_table = false;
    for (std::string line; std::getline(f, line);) {
        if (line.rfind("| name | unit | min | max | default | meaning |", 0) == 0) in_table = true;
        else if (in_table && line.rfind("|", 0) != 0) in_table = false;
        else if (in_table && line.rfind("| ---", 0) != 0) {
            const auto c = cells(line);
            ASSERT_EQ(c.size(), 6u) << line;
            rows[c[0]] = c;
        }
    }
    ASSERT_EQ(rows.size(), size_t(kParamCount));
    for (uint8_t i = 0; i < kParamCount; ++i) {
        const ParamId id = ParamId(i);
        const ParamInfo info = param_info(id);
        ASSERT_TRUE(rows.count(info.name)) << info.name;
        const auto& r = rows[info.name];
        char buf[16];
        format_param(id, info.def, buf);
        EXPECT_EQ(r[4], buf) << info.name << " default";
        EXPECT_EQ(r[1], param_unit(id)) << info.name << " unit";
        EXPECT_EQ(r[5], param_description(id)) << info.name << " meaning";
        if (info.decimals != kEnumeration) {
            format_param(id, info.min, buf);
            EXPECT_EQ(r[2], buf) << info.name << " min";
            format_param(id, info.max, buf);
            EXPECT_EQ(r[3], buf) << info.name << " max";
        }
    }
}
