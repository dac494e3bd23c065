"""The scripts behind ``CALIBRATION.md``, kept so that its numbers can be regenerated.

``early_stop``  ``scan_until_regular`` against the full-horizon ``scan`` at the parameter
                points of the validated box (CALIBRATION.md section 7)
``classify_stop`` ``classify``'s ``stop_after`` rules against the full horizon, derived from
                one full run on a sub-grid of Fig. 3's (CALIBRATION.md section 8)
"""
