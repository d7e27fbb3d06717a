# Placeholder until the sample workflow lands: prove that the build produced working tools.
BIN ?= ../build/bin
all:
	@ls $(BIN) 2>/dev/null || true
