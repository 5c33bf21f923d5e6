# Gadget-4 compile-time options for the runs of jobscripts/gadget4_ics.slurm (copy to Gadget-4's
# source folder as Config.sh, then `make -j`). They match jobscripts/gadget4/param.txt: with other
# options Gadget-4 asks for other parameters (it stops on a missing or an unknown one).

PERIODIC                 # periodic box
SELFGRAVITY              # gravity between the particles
TREEPM_NOTIMESPLIT       # TreePM without a separate long-range time step (needs ActivePartFracForPMinsteadOfEwald)
PMGRID=1024              # PM mesh per side: the particle count per side (2048 for better long-range accuracy)
ASMTH=1.25               # tree/PM split scale in units of the PM cell
RANDOMIZE_DOMAINCENTER   # shift the domain each step: no imprint of the decomposition

NTYPES=2                 # particle types 0 (gas, empty) and 1 (dark matter): SofteningClassOfPartType0..1
NSOFTCLASSES=1           # one softening length (SofteningComovingClass0)

POSITIONS_IN_64BIT       # integer positions with 64 bits: enough resolution across a 1600 Mpc/h box
IDS_64BIT                # particle IDs of 64 bits (1024^3 fits in 32, but bispec ics may write 64)
