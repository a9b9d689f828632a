"""The workflow's stages against fleetmap's stage table (ctest
workflow.stages_match_fleetmap). Usage: stages_test.py FLEETMAP_BINARY."""

import os
import sys
import unittest

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "workflow"))
import fleetmap_jobs  # noqa: E402

FLEETMAP = sys.argv.pop(1) if len(sys.argv) > 1 else "build/fleetmap"

LISTING = ("plan\tplan\nsimulate\tflight\ncapture\timages\ttruth\tgcp_list.txt\tgeo.txt\n"
           "mosaic\tmap\nreport\treport\n")


class Stages(unittest.TestCase):
    def test_the_workflow_matches_the_binary(self):
        fleetmap_jobs.check_stages(FLEETMAP)

    def test_a_stage_the_workflow_lacks_is_an_error(self):
        listing = LISTING.replace("capture\t", "check\tcheck\ncapture\t")
        with self.assertRaisesRegex(fleetmap_jobs.JobsError, "out of date"):
            fleetmap_jobs.check_stage_listing(listing)

    def test_an_output_the_stage_no_longer_writes_is_an_error(self):
        listing = LISTING.replace("simulate\tflight", "simulate\tflights")
        with self.assertRaisesRegex(fleetmap_jobs.JobsError, "flight/metrics.csv"):
            fleetmap_jobs.check_stage_listing(listing)

    def test_the_listing_this_test_edits_is_the_binarys(self):
        import subprocess
        out = subprocess.run([FLEETMAP, "--list-stages"], capture_output=True, text=True,
                             check=True).stdout
        self.assertEqual(out, LISTING)


if __name__ == "__main__":
    unittest.main()
