# The whole sample workflow (samples/Makefile) at small sizes: needs every tool built.
sg_test(samples_workflow_test SOURCES samples_workflow_test.cpp
        DEPS nlohmann_json::nlohmann_json LABELS samples TIMEOUT 900)
