"""Typed config files: machine models, scenes (and later sweeps and calibrations)."""

from .base import Node, Rule, dump, validate
from .load import (apply_overrides, detect_kind, load_machine, load_scene, machine_from_dict,
                   parse_overrides, read_yaml_file)
from .machine import MachineConfig
from .scene import CameraCfg, SceneConfig, TransferCfg, VolumeSource

__all__ = ["Node", "Rule", "dump", "validate", "apply_overrides", "detect_kind", "load_machine",
           "load_scene", "machine_from_dict", "parse_overrides", "read_yaml_file",
           "MachineConfig", "SceneConfig", "CameraCfg", "TransferCfg", "VolumeSource"]
