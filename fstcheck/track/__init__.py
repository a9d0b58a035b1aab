"""Track models: specification (one rail's share), element matrices and FE assembly."""
from fstcheck.track.spec import (RailSpec, SlabSpec, SupportSpec, TrackSpec, ViaductSpec,
                                 track_spec_from_case)
from fstcheck.track.assemble import TrackSystem, build_track, cell_length, centred_offsets, model_length

__all__ = ["RailSpec", "SlabSpec", "SupportSpec", "TrackSpec", "ViaductSpec", "TrackSystem",
           "build_track", "cell_length", "centred_offsets", "track_spec_from_case"]
