# Sharp LH52256C-70: 32K x 8 CMOS static RAM, 70 ns, 5 V: a smaller, faster SRAM of the era.
schema_version: 1
name: lh52256c-70
kind: sram
capacity_bits: 262144         # 32,768 words x 8 bits
width_bits: 8                 # data pins
cycle_ns: 70                  # read cycle tRC (min)
active_power_w: 0.125         # one chip at minimum cycle (typical)
standby_power_w: 0.000003     # one chip deselected, CMOS levels (typical)
price_usd: 8.0                # one chip
year: 1991                    # of the price
sources:
  capacity_bits: "Sharp LH52256C/CH CMOS 256K (32K x 8) Static RAM data sheet, title"
  width_bits: "Sharp LH52256C/CH data sheet, title: 32K x 8"
  cycle_ns: "Sharp LH52256C/CH data sheet, p. 4, read cycle: tRC 70 ns min (-70)"
  active_power_w: "Sharp LH52256C/CH data sheet, p. 4, DC characteristics: ICC 25 mA typ at minimum cycle, 5 V"
  standby_power_w: "Sharp LH52256C/CH data sheet, p. 4, DC characteristics: ISB 0.6 uA typ (CE >= VCC - 0.2 V), 5 V"
  price_usd: "assumption: about 5 times DRAM's $46 a MB of 1990 (J. C. McCallum's memory price series, jcmit.net/memoryprice.htm) for 0.03 MB, rounded up for the faster grade; not a quoted price"
  year: "the year of the price's assumption"
