# bench/floor/floor.mk - the floor programs of `make bench` (issue 11): what decoding alone and PNG
# encoding alone cost, to compare polvis-c's end-to-end time with (bench/floor/README.md).
#   build/polvis-floor-decode  decodes every chunk of an EXR with OpenEXRCore as polvis-c does (-j N)
#   build/polvis-floor-encode  re-encodes given PNGs with polvis-c's PNG writer, tools/png (-j N)
# Both are linked against the same OpenEXRCore / libpng as polvis-c; tests/cli runs them (floor-programs).
FLOOR_DECODE := $(BUILD)/polvis-floor-decode
FLOOR_ENCODE := $(BUILD)/polvis-floor-encode

all: $(FLOOR_DECODE) $(FLOOR_ENCODE)

.PHONY: floor
floor: $(FLOOR_DECODE) $(FLOOR_ENCODE) ## build the decode-only and encode-only floor programs (build/polvis-floor-*)

# Header dependencies as in the top Makefile: -MMD writes build/polvis-floor-*.d, included below.
-include $(wildcard $(FLOOR_DECODE).d $(FLOOR_ENCODE).d)

# The direct decompression is the reader's own, tools/exr/tool_exr_direct.c of the tools' library (the
# linker takes that object alone: it needs only OpenEXRCore).
$(FLOOR_DECODE): bench/floor/floor_decode.c $(FLOOR_DECODE).d $(TOOLS_LIB) $(DEPS_STAMP)
	$(CC) $(TOOL_FLAGS) -Itools/exr $(EXR_CFLAGS) $(DEP_FLAGS) -pthread $(CFLAGS) $(MOREFLAGS) $(LDFLAGS) -o $@ $< \
	    $(TOOLS_LIB) $(EXR_LIBS) -lpthread -lm

# The PNG writer is polvis-c's own, the room tools/png of the tools' library ($(TOOLS_LIB), tools/tools.mk).
$(FLOOR_ENCODE): bench/floor/floor_encode.c $(FLOOR_ENCODE).d $(TOOLS_LIB) $(DEPS_STAMP)
	$(CC) $(TOOL_FLAGS) $(TOOLS_CFLAGS) $(PNG_CFLAGS) $(DEP_FLAGS) -pthread $(CFLAGS) $(MOREFLAGS) $(LDFLAGS) -o $@ $< \
	    $(TOOLS_LIB) $(PNG_LIBS) $(DEFLATE_LIBS) $(ZLIB_LIBS) -lpthread -lm

# `make bench-floor`: polvis-c end to end against its floor (decode-only + encode-only of the same
# images, same thread count) on the demo scene; wall seconds from one run, not a test.
.PHONY: bench-floor
bench: bench-floor
bench-floor: $(CLI_BIN) $(FLOOR_DECODE) $(FLOOR_ENCODE) ## polvis-c --all against decode-only + encode-only floors (-j1, -j2)
	@d=$(BUILD)/bench-floor; rm -rf $$d; mkdir -p $$d; $(CLI_BIN) -q --demo-exr $$d/demo.exr; \
	for j in 1 2; do \
	  t0=$$(date +%s.%N); $(CLI_BIN) -q -j$$j --all $$d/demo.exr -o $$d/out$$j/ || exit 1; t1=$$(date +%s.%N); \
	  dec=$$($(FLOOR_DECODE) -j$$j $$d/demo.exr | sed 's/.*: \([0-9.]*\) s$$/\1/'); \
	  enc=$$($(FLOOR_ENCODE) -j$$j $$d/out$$j/*.png | sed 's/.*: \([0-9.]*\) s (.*/\1/'); \
	  awk -v a=$$t0 -v b=$$t1 -v d=$$dec -v e=$$enc -v j=$$j 'BEGIN{printf "bench-floor: demo.exr --all -j%d: polvis-c %.3f s, floor %.3f s (decode %.3f + encode %.3f), ratio %.2f\n", j, b - a, d + e, d, e, (b - a) / (d + e)}'; \
	done
