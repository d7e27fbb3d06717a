# One CAD model, end to end, as one watertight multi-block surface grid:
#
#   STEP -> sg-import -> sg-block (--make-rules) -> sg-tfi --blocks -> sg-smooth -> sg-quality
#        -> sg-export --blocks (CGNS with 1-to-1 connectivity and BCs; Plot3D oriented)
#
# Run by `make model` in this folder (the Makefile beside this file), once per model:
#   make -f model.mk MODEL=NAME STEP=FILE.step SPACING=H [SMOOTH='...'] [FLOATING=1] [OUT=out]
#        [BIN=...]
# FLOATING=1 smooths all blocks in one run with their shared edges floating (the rocket's circles
# get their right angles back, paper Fig. 3); otherwise every block by itself, shared sides held.
# The per-block rules come from sg-block's --make-rules fragment, which make includes (and
# remakes first), so `make -j` grids and smooths the blocks in parallel. The quality step gates
# the model: every interface node matched to the bit (model.unmatched==0), no hole the blocking
# did not declare, no folded cell; the CGNS is written only when it passes.

BIN     ?= ../build/bin
OUT     ?= out
SMOOTH  ?=
D       := $(OUT)/model/$(MODEL)
PATCHES := $(D)/$(MODEL).nurbs.json
BLOCKS  := $(D)/$(MODEL).blocks.json
RULES   := $(D)/$(MODEL).mk

# Read by the fragment's rules.
SG_TFI       := $(BIN)/sg-tfi
SG_BLOCK_DIR := $(D)/grids

.PHONY: all
.DELETE_ON_ERROR:
.SECONDARY:

all: $(D)/$(MODEL).cgns $(D)/$(MODEL).xyz
	@cat $(D)/quality.txt

$(PATCHES): $(STEP) $(BIN)/sg-import
	mkdir -p $(D)
	$(BIN)/sg-import $< -o $@

$(BLOCKS) $(RULES) &: $(PATCHES) $(BIN)/sg-block
	$(BIN)/sg-block $(PATCHES) --spacing $(SPACING) --skip-unsupported -o $(BLOCKS) \
	  --make-rules $(RULES)

-include $(RULES)

ELL := $(SG_BLOCK_GRIDS:.tfi.sgrid=.ell.sgrid)

$(SG_BLOCK_DIR)/%.tfi.sgrid: $(SG_TFI)
ifeq ($(FLOATING),1)
# One run over every block: the shared CAD edges' nodes slide along them, the cuts inside a face
# move as interior lines (sg-smooth --bc shared=floating); its outputs keep the inputs' names.
$(ELL) &: $(SG_BLOCK_GRIDS) $(BIN)/sg-smooth
	rm -rf $(D)/floating
	$(BIN)/sg-smooth $(PATCHES) --blocks $(BLOCKS) $(SG_BLOCK_GRIDS) $(SMOOTH) \
	  --bc shared=floating -o $(D)/floating
	for b in $(SG_BLOCKS); do mv $(D)/floating/$$b.tfi.sgrid $(SG_BLOCK_DIR)/$$b.ell.sgrid; done
	rmdir $(D)/floating
else
$(SG_BLOCK_DIR)/%.ell.sgrid: $(SG_BLOCK_DIR)/%.tfi.sgrid $(BIN)/sg-smooth
	$(BIN)/sg-smooth $(PATCHES) $< $(SMOOTH) -o $@
endif

$(D)/quality.txt: $(ELL) $(BIN)/sg-quality
	$(BIN)/sg-quality --blocks $(BLOCKS) $(ELL) --summary --html $(D)/quality.html \
	  --json $(D)/quality.json --require 'model.unmatched==0' \
	  --require 'model.undeclared_free_edges==0' --require 'count_folded==0' > $@.tmp
	mv $@.tmp $@

$(D)/$(MODEL).cgns: $(D)/quality.txt $(BIN)/sg-export
	$(BIN)/sg-export --blocks $(BLOCKS) $(ELL) --format cgns -o $@

$(D)/$(MODEL).xyz: $(D)/quality.txt $(BIN)/sg-export
	$(BIN)/sg-export --blocks $(BLOCKS) $(ELL) --format plot3d -o $@
