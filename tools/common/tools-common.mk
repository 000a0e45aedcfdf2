# tools/common/tools-common.mk - build/libpolvis-tools.a, the code shared by the polvis tools (polvis-c,
# build/exrgen and the CLI tests): exit statuses (tool_status.h), one-line messages (tool_msg.c), the
# one atomic-output writer (tool_output.c) and the OpenEXR writer (tool_exrwrite.c and its checks
# tool_exrcheck.c, OpenEXRCore).
# Not installed; not part of libpolvis. Included before cli/cli.mk and conformance/gen/exrgen.mk.
# tool_output.py is the same writer for the repository's Python scripts (spec/worked_examples.py,
# conformance/adapters/independent.py); it is imported from here, not built.
TOOLS_COMMON_SRCS := tools/common/tool_msg.c tools/common/tool_output.c tools/common/tool_exrwrite.c \
                     tools/common/tool_exrcheck.c
TOOLS_COMMON_HDRS := tools/common/tool_msg.h tools/common/tool_output.h tools/common/tool_exrwrite.h \
                     tools/common/tool_status.h
TOOLS_COMMON_OBJS := $(patsubst tools/common/%.c,$(BUILD)/tools-common/%.o,$(TOOLS_COMMON_SRCS))
TOOLS_LIB := $(BUILD)/libpolvis-tools.a
TOOLS_CFLAGS := -Itools/common

all: $(TOOLS_LIB)

# Headers: each object's .d file (DEP_FLAGS in the top Makefile).
$(TOOLS_COMMON_OBJS): $(BUILD)/tools-common/%.o: tools/common/%.c $(BUILD)/tools-common/%.d $(DEPS_STAMP)
	@mkdir -p $(@D)
	$(CC) $(TOOL_FLAGS) $(TOOLS_CFLAGS) $(EXR_CFLAGS) $(DEP_FLAGS) $(CFLAGS) $(MOREFLAGS) -c $< -o $@

$(TOOLS_LIB): $(TOOLS_COMMON_OBJS)
	@rm -f $@
	$(AR) rcs $@ $(TOOLS_COMMON_OBJS)
