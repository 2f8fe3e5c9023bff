#pragma once
#define PSCONTROL_VERSION "0.1.0"
