"""Typed config files: machine models, scenes, sweeps, searches and calibrations.

Every YAML file the tool reads becomes a tree of frozen, strict nodes at this edge;
model code never sees a dict.  An error is one :class:`dse.errors.InputError` naming
the file, the dotted key, the value and the rule (and the fix where there is one).

* :mod:`.base` -- :class:`Node`, :class:`Rule`, :func:`validate` (pydantic errors to
  one InputError), :func:`dump`;
* :mod:`.yamlsafe` -- bounded YAML parsing (no duplicate keys, NaN or alias bombs);
* :mod:`.load` -- reading files, ``--set`` overrides, :func:`load_machine`,
  :func:`load_scene`, :func:`detect_kind`;
* the files: :mod:`.machine` (``models/*.yaml``), :mod:`.scene`
  (``models/scenes/*.yaml``), :mod:`.sweep` (``dse sweep``), :mod:`.search`
  (``dse optimize``), :mod:`.calibration` (``dse calibrate``);
* :mod:`.keys` -- the machine's dotted keys, shared by the sweep, search and
  calibration files;
* :mod:`.validate` -- ``dse validate``: any file checked by its kind;
* :mod:`.notes` -- warnings for valid but strange machines.

An expectations file of ``dse check`` is read by :mod:`dse.expect.spec`.
"""

from .base import Node, Rule, dump, validate
from .load import (apply_overrides, detect_kind, load_machine, load_scene, machine_from_dict,
                   parse_overrides, read_yaml_file)
from .machine import MachineConfig
from .scene import CameraCfg, SceneConfig, TransferCfg, VolumeSource

__all__ = ["Node", "Rule", "dump", "validate", "apply_overrides", "detect_kind", "load_machine",
           "load_scene", "machine_from_dict", "parse_overrides", "read_yaml_file",
           "MachineConfig", "SceneConfig", "CameraCfg", "TransferCfg", "VolumeSource"]
