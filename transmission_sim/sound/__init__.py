"""Housing acceleration as sound: band-limited resampling to an audio rate and calibrated WAV files.

``transmission-sim listen BAG --channel CH --out FILE.wav`` (:func:`listen`). No ROS import.
"""

from transmission_sim.sound.render import Calibration, ListenResult, listen, read_wav, resample, write_wav

__all__ = ["Calibration", "ListenResult", "listen", "read_wav", "resample", "write_wav"]
