// psctl's parameter file: what pull writes, push reads back identically; every bad line is reported with
// its line number, and nothing is returned when any line is bad; push sets the entries in an order that
// reads back as written.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <stdexcept>

#include "board_cmd.hpp"
#include "param_file.hpp"

using namespace psctl;
using pscontrol::ParamId;

namespace {
std::string errors_of(const std::string& text) {
    try {
        parse_params(text, "f.txt");
    } catch (const std::invalid_argument& e) {
        return e.what();
    }
    return "";
}
}  // namespace

TEST(ParamFile, WhatPullWritesParsesBackToTheSameValues) {
    std::vector<std::pair<ParamId, std::string>> v;
    for (uint8_t i = 0; i < pscontrol::kParamCount; ++i) {
        const auto info = pscontrol::param_info(ParamId(i));
        v.emplace_back(ParamId(i), param_text(ParamId(i), info.def));
    }
    v[2].second = "1.250";  // kr
    const std::string text = format_param_file(v, "# header\n");
    EXPECT_NE(text.find("tv = 0.110          # s: sampling period T_v"), std::string::npos) << text;
    const auto back = parse_params(text, "f.txt");
    ASSERT_EQ(back.size(), v.size());
    for (size_t i = 0; i < v.size(); ++i) {
        EXPECT_EQ(back[i].id, v[i].first);
        EXPECT_EQ(back[i].text, v[i].second);
        EXPECT_EQ(back[i].line, int(i) + 2);
    }
    EXPECT_EQ(back[2].raw, 1250);
}

TEST(ParamFile, AcceptsFreeSpacingCommentsAndShortDecimals) {
    const auto e = parse_params("  # comment\n\nkr=1.5\n  tv   =   0.05   # s\nalgo = euler-pi\n", "f");
    ASSERT_EQ(e.size(), 3u);
    EXPECT_EQ(e[0].text, "1.500");
    EXPECT_EQ(e[1].raw, 50);
    EXPECT_EQ(e[1].line, 4);
    EXPECT_EQ(e[2].text, "euler-pi");
}

TEST(ParamFile, NamesEveryBadLine) {
    const std::string err = errors_of("kr = 1\nkp = 2\nti = fast\nkr = 2\ntv = 20\nalgo = pid\njust words\ntd = 1 2\n");
    EXPECT_NE(err.find("f.txt:2: unknown parameter 'kp'"), std::string::npos) << err;
    EXPECT_NE(err.find("f.txt:3: ti = fast: bad number"), std::string::npos) << err;
    EXPECT_NE(err.find("f.txt:4: kr is given twice (first on line 1)"), std::string::npos) << err;
    EXPECT_NE(err.find("f.txt:5: tv = 20: out of range (0.005 .. 10.000)"), std::string::npos) << err;
    EXPECT_NE(err.find("f.txt:6: algo = pid: unknown choice"), std::string::npos) << err;
    EXPECT_NE(err.find("f.txt:7: expected 'name = value'"), std::string::npos) << err;
    EXPECT_NE(err.find("f.txt:8: td: expected one value"), std::string::npos) << err;
    EXPECT_EQ(errors_of("kr = 1\n"), "");
}

TEST(ParamFile, PulledFileGivesEachNumbersRangeFromTheTable) {
    std::vector<std::pair<ParamId, std::string>> v;
    for (uint8_t i = 0; i < pscontrol::kParamCount; ++i)
        v.emplace_back(ParamId(i), param_text(ParamId(i), pscontrol::param_info(ParamId(i)).def));
    const std::string text = format_param_file(v, "");
    EXPECT_NE(text.find("kr = 1.000          # gain K_R (K_P) (0.000 .. 30.000)\n"), std::string::npos) << text;
    EXPECT_NE(text.find("tv = 0.110          # s: sampling period T_v (0.005 .. 10.000)\n"), std::string::npos) << text;
    EXPECT_NE(text.find("m = 0.000           # V: manual output (0.000 .. 5.000)\n"), std::string::npos) << text;
    // an enumeration's description lists its choices; no numeric range is made up for it
    EXPECT_NE(text.find("algo = ps           # control law: ps, euler-pi, euler-pid, bilinear-pi, bilinear-pid\n"),
              std::string::npos) << text;
}

TEST(ParamFile, AnEmptyFileOrADirectoryIsRefused) {
    const std::string empty = "/tmp/psctl-test-" + std::to_string(getpid()) + "-empty.txt";
    std::ofstream(empty) << "# only a comment\n\n";
    for (const std::string& path : {empty, std::string("/tmp")}) {
        try {
            read_param_file(path);
            ADD_FAILURE() << path << " was read as a parameter file";
        } catch (const std::invalid_argument& e) {
            const std::string want = path == empty ? ": no parameters in the file" : ": is a directory";
            EXPECT_NE(std::string(e.what()).find(path + want), std::string::npos) << e.what();
        }
    }
    std::remove(empty.c_str());
}

namespace {
std::string order_of(const std::string& text) {
    std::string names;
    for (const auto& e : push_order(parse_params(text, "f"))) names += std::string(pscontrol::param_info(e.id).name) + " ";
    return names;
}
}  // namespace

TEST(ParamFile, PushSetsMAfterASwitchToManualAndBeforeASwitchToAuto) {
    // the firmware's switch to manual copies the output into m; a switch to auto starts from m
    EXPECT_EQ(order_of("mode = manual\nm = 2\nkr = 1\nw = 1\n"), "kr w mode m ");
    EXPECT_EQ(order_of("m = 2\nmode = auto\nkr = 1\n"), "kr m mode ");
    EXPECT_EQ(order_of("m = 2\nkr = 1\n"), "kr m ");
    EXPECT_EQ(order_of("mode = manual\nti = 1\n"), "ti mode ");
}
