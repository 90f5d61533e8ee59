# Lattice ECP5 LFE5U-85F (CABGA381): the FPGA the register-transfer twin is synthesised for
# (dse/rtl/synth.py, reports/rtl/fit.json).
schema_version: 1
name: lfe5u-85f
kind: fpga
luts: 83640                   # 4-input LUTs
ffs: 83640                    # flip-flops (registers)
brams: 208                    # 18-kbit block RAMs (sysMEM EBR, DP16KD)
dsps: 156                     # 18 x 18 multipliers (MULT18X18D)
static_power_w: 0.1           # the device configured and idle
typical_power_w: 1.5          # the device at about 75 % fill and 50 MHz
price_usd: 45.0               # one device
year: 2024                    # of the price
sources:
  luts: "Lattice ECP5 and ECP5-5G Family data sheet FPGA-DS-02012, Table 1.1: LFE5U-85, 84K LUTs (83,640, as dse/rtl/synth.py)"
  ffs: "assumption: two registers a slice beside its two LUT4s (FPGA-DS-02012, the PFU's slice), so as many flip-flops as LUTs"
  brams: "Lattice FPGA-DS-02012, Table 1.1: LFE5U-85, 208 sysMEM blocks (18 kbit)"
  dsps: "Lattice FPGA-DS-02012, Table 1.1: LFE5U-85, 156 18 x 18 multipliers"
  static_power_w: "assumption: about 0.1 W static at 1.1 V core, room temperature (Lattice Power Calculator not run)"
  typical_power_w: "assumption: about 1.5 W for a design filling three quarters of the device at 50 MHz (Lattice Power Calculator not run)"
  price_usd: "assumption: distributor price of an LFE5U-85F-6BG381C in ones, 2024, about $45; not a quoted price"
  year: "the year of the price's assumption"
