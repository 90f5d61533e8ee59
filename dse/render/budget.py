"""Memory budget of a render: requests too large for this computer are refused up front.

A screen or a synthetic volume whose arrays could not fit in the computer's memory is an
InputError raised *before* anything of that size is allocated, with the memory the request
would need in the message (numpy would otherwise fail half-way with a traceback, or the
emulator spend minutes setting up bands before its frame buffer allocation fails).
"""

from __future__ import annotations

import os

from ..errors import InputError

__all__ = ["memory_limit_bytes", "IMAGE_BYTES_PER_PIXEL", "SYNTHETIC_BYTES_PER_VOXEL",
           "check_image_memory", "check_volume_memory", "format_bytes"]

#: Bytes a rendered pixel costs at its peak: the float64 RGB and Z buffers (32 B), their
#: reshaped / filtered copies (32 B) and the float32 image written out (12 B), rounded up.
IMAGE_BYTES_PER_PIXEL = 80
#: Bytes a generated voxel costs at its peak: the generators' float64 coordinate grids and
#: field (4 x 8 B), the uint8 voxels, their masked copy and the three VMU banks (5 B).
SYNTHETIC_BYTES_PER_VOXEL = 40


def memory_limit_bytes() -> int:
    """The computer's physical memory (bytes); 16 GiB when the system does not say."""
    try:
        return int(os.sysconf("SC_PAGE_SIZE")) * int(os.sysconf("SC_PHYS_PAGES"))
    except (ValueError, OSError, AttributeError):
        return 16 << 30


def format_bytes(n: int) -> str:
    """``n`` bytes in words, e.g. ``"745.1 GiB (800,000,000,000 bytes)"``."""
    units = ["bytes", "KiB", "MiB", "GiB", "TiB", "PiB", "EiB"]
    x, k = float(n), 0
    while x >= 1024 and k < len(units) - 1:
        x, k = x / 1024, k + 1
    return f"{x:.1f} {units[k]} ({n:,} bytes)" if k else f"{n:,} bytes"


def check_image_memory(width: int, height: int, source: str = "(machine)") -> None:
    """Refuse a ``width`` x ``height`` render whose frame buffers would not fit in memory."""
    need = int(width) * int(height) * IMAGE_BYTES_PER_PIXEL
    limit = memory_limit_bytes()
    if need > limit:
        raise InputError(f"a {width}x{height} image needs about {format_bytes(need)} to "
                         f"render, more than this computer's memory ({format_bytes(limit)})",
                         source=source, key="screen.width", value=int(width),
                         fix="render a smaller screen")


def check_volume_memory(dims, source: str = "(scene)", key: str = "volume.size") -> None:
    """Refuse a synthetic volume of ``dims`` voxels whose generation would not fit in memory."""
    nx, ny, nz = (int(d) for d in dims)
    need = nx * ny * nz * SYNTHETIC_BYTES_PER_VOXEL
    limit = memory_limit_bytes()
    if need > limit:
        raise InputError(f"a {nx}x{ny}x{nz} volume needs about {format_bytes(need)} to "
                         f"generate and store, more than this computer's memory "
                         f"({format_bytes(limit)})", source=source, key=key,
                         value=[nx, ny, nz], fix="use a smaller volume.size")
