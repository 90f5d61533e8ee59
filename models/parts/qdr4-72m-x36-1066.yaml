# A 72-Mbit QDR-IV SRAM, 2M x 36, 1066 MHz (today's; as Infineon/Cypress and GSI sell
# them): the one kind of discrete memory chip whose random read cycle is under the 2 ns
# of models/tech-wide.yaml.  Every figure is an assumption: the organisation and clock
# are the product family's as its tables list them, the power and price estimates (no
# data sheet was at hand here).
schema_version: 1
name: qdr4-72m-x36-1066
kind: sram
capacity_bits: 75497472       # 2,097,152 words x 36 bits (72 Mbit)
width_bits: 36                # data pins of one port, DQA0-DQA35
cycle_ns: 0.938               # one random read a clock on a port at 1066 MHz
active_power_w: 2.6           # one chip while it cycles
standby_power_w: 0.9          # one chip while it does not (its DLL and inputs stay on)
price_usd: 120.0              # one chip
year: 2024                    # of the price
sources:
  capacity_bits: "assumption: the 72 Mbit x36 (2M words) organisation of the QDR-IV SRAM family (Infineon/Cypress CY7C41xxKV13, GSI SigmaQuad-IV) as its product tables list it; not read from a data sheet page here"
  width_bits: "assumption: the family's x36 data bus a port, as above"
  cycle_ns: "assumption: the family's 1066 MHz clock, as above, one random transaction a port a clock (random transaction rate 2132 MT/s over two ports); 1 / 1066 MHz = 0.938 ns"
  active_power_w: "assumption: about 2 A at the 1.3 V core supply with both ports cycling at 1066 MHz, the order of a QDR-IV data sheet's IDD; not read from one here"
  standby_power_w: "assumption: about a third of the active figure: a QDR-IV SRAM has no deep standby, its DLL and input receivers stay powered while deselected"
  price_usd: "assumption: distributor price of a 72 Mbit QDR-IV SRAM in hundreds, 2024, about $120; not a quoted price"
  year: "the year of the price's assumption"
