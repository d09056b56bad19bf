"""Shared fixtures (tiny worlds built in code, so tests need no world files) and the ``slow`` mark.

``python -m pytest -q`` runs everything (CI's command); ``python -m pytest -q -m "not slow"``
is the fast subset for the edit loop (docs/testing.md, "The fast subset"). A test is slow when
it took 2 s or more in a measured full run (load about 5 on two cores, about 0.5 s on a quiet
machine), or 0.6 s or more in a measured run of the fast subset (load about 4): whole-run
physics, subprocesses of the installed command, fuzzing, mypy, a virtual display, a browser,
a sweep or a study in miniature. ``SLOW`` lists them, by file, test or parametrised case, with the
seconds measured; a new test may also carry ``@pytest.mark.slow`` itself.
"""

from __future__ import annotations

import pytest

from bullet_search.world.model import Box, Cylinder, StartArea, World

SLOW: dict[str, tuple[str, ...]] = {  # file -> its slow tests (empty: all of it); seconds
    "tests/backends/bullet/test_robots_keep_apart.py": (
        "test_eight_robots_never_touch[frontier-200]",  # 6.9 s
        "test_eight_robots_never_touch[prs-400]",  # 3.5 s
        "test_the_time_robots_give_way_is_booked_as_yielding",  # 4.4 s
    ),
    "tests/experiments/test_report_browser.py": (),  # 15.7 s, 2 tests
    "tests/experiments/test_store_exact.py": (
        "test_timing_and_many_robot_rows",  # 4.7 s
    ),
    "tests/experiments/test_sweep_cli.py": (
        "test_bad_input_is_one_line_exit_2_and_writes_nothing",  # 0.7 s
        "test_sweep_stores_every_run_and_resume_runs_only_missing",  # 7.4 s
        "test_a_failing_run_is_stored_with_its_error_and_the_rest_complete",  # 3.0 s
        "test_a_worker_that_dies_fails_its_runs_and_the_sweep_goes_on",  # 2.6 s
    ),
    "tests/experiments/test_sweep_compare.py": (),  # 5.4 s, 3 tests
    "tests/experiments/test_sweep_dask.py": (),  # 9.9 s, 1 test
    "tests/experiments/test_sweep_processes.py": (
        "test_workers_die_when_the_sweep_is_killed",  # 1.0 s
        "test_sigterm_stops_the_sweep_and_every_worker",  # 0.6 s
        "test_a_crashing_run_fails_alone_and_its_neighbours_still_run",  # 3.8 s
    ),
    "tests/experiments/test_sweep_report.py": (),  # 9.6 s, 4 tests
    "tests/experiments/test_sweep_resume.py": (),  # 15.5 s, 2 tests
    "tests/hostile/test_console_script.py": (
        "test_bad_run_input_exit_2_one_line_nothing_written",  # 3.1 s
        "test_bad_subcommands_and_values_exit_2",  # 41.6 s
        "test_a_damaged_database_is_one_line",  # 9.1 s
        "test_traceback_only_at_debug_level",  # 2.5 s
        "test_interrupting_a_rerun_keeps_the_old_result",  # 53.0 s, 4 tests
    ),
    "tests/hostile/test_fuzz.py": (),  # 78.0 s, 5 tests
    "tests/hostile/test_fuzz_readback.py": (
        "test_a_run_folders_series_replays_or_fails_in_one_line",  # 0.9 s
        "test_a_run_folders_json_replays_or_fails_in_one_line",  # 3.8 s
        "test_overlay_entries_of_any_shape_are_drawn_or_skipped",  # 4.5 s
        "test_a_stores_json_columns_report_or_fail_in_one_line",  # 6.3 s
    ),
    "tests/hostile/test_store_rows.py": (),  # 10.0 s, 21 tests
    "tests/navigation/test_zigzag.py": (
        "test_zigzag_defers_the_lane_pieces_behind_a_long_wall[True-4.0]",  # 2.3 s
    ),
    "tests/render/test_gui_window.py": (),  # 105.1 s, 3 tests
    "tests/render/test_plots.py": (),  # 3.0 s, 2 tests
    "tests/render/test_plotworker.py": (
        "test_the_child_draws_the_same_pixels_as_the_parent",  # 3.5 s
    ),
    "tests/simulation/test_determinism.py": (),  # 8.9 s, 3 tests
    "tests/simulation/test_frontier_run.py": (),  # 30.1 s, 2 tests
    "tests/strategies/sos/test_sos_runs.py": (
        "test_regions_of_a_meeting_never_overlap_each_other_or_the_leaders_history[4-0]",  # 2.5 s
        "test_regions_of_a_meeting_never_overlap_each_other_or_the_leaders_history[4-1]",  # 2.7 s
        "test_regions_of_a_meeting_never_overlap_each_other_or_the_leaders_history[6-2]",  # 3.4 s
        "test_fresh_regions_occur_at_n8_with_the_papers_rules",  # 9.5 s
        "test_a_travelling_robot_does_not_stand_still_at_the_end_of_a_wall",  # 3.3 s
        "test_a_travelling_robot_does_not_drive_a_dead_end_again_at_every_replan",  # 2.4 s
        "test_a_remnant_pocket_behind_a_wall_is_weighed_by_the_way_round_the_wall",  # 3.6 s
    ),
    "tests/strategies/test_conformance.py": (
        "test_registered_strategy_conforms[ars-grid]",  # 0.6 s
        "test_registered_strategy_conforms[ars-bullet]",  # 3.8 s
        "test_registered_strategy_conforms[frontier-bullet]",  # 3.5 s
        "test_registered_strategy_conforms[prs-bullet]",  # 3.8 s
        "test_registered_strategy_conforms[sos-bullet]",  # 9.1 s
        "test_registered_strategy_conforms[sos-plus-bullet]",  # 4.8 s
        "test_bullet_bodies_stay_apart_in_a_meeting_crowd",  # 2.1 s
    ),
    "tests/test_config_files.py": (),  # 15.7 s, 10 tests
    "tests/test_examples.py": (),  # 16.0 s, 3 tests
    "tests/test_packaging.py": (),  # 21.9 s, 4 tests
    "tests/test_readme.py": (),  # 12.0 s, 2 tests
    "tests/test_types.py": (),  # 70.4 s, 1 test
    "tests/world/test_world_generate.py": (
        "test_the_smallest_and_the_thinnest_sizes_generate[size2-None]",  # 0.6 s
        "test_a_density_that_cannot_fit_names_the_cover_that_did",  # 3.6 s
        "test_the_smallest_and_the_thinnest_sizes_generate[size0-None]",  # 2.9 s
        "test_the_smallest_and_the_thinnest_sizes_generate[size3-0.01]",  # 2.4 s
    ),
    "tests/backends/bullet/test_avoidance.py": (
        "test_a_crowd_converging_on_one_point_never_touches",  # 0.8 s
    ),
    "tests/backends/bullet/test_backend.py": (
        "test_no_c_level_output_reaches_the_terminal",  # 0.9 s
        "test_identical_runs_give_identical_poses",  # 0.6 s
    ),
    "tests/cli/test_logging.py": (
        "test_quiet_prints_the_run_folder_alone_and_warning_level_keeps_the_table",  # 0.7 s
    ),
    "tests/cli/test_params_cli.py": (
        "test_installed_command_exit_status",  # 1.5 s
    ),
    "tests/cli/test_run_cli.py": (
        "test_short_grid_run_writes_the_run_folder",  # 2.2 s
    ),
    "tests/cli/test_tables.py": (
        "test_report_and_sweep_list_take_formats_and_q_keeps_one_line",  # 11.4 s
        "test_a_sweep_with_q_prints_the_database",  # 2.3 s
        "test_run_tables_in_each_format_agree_with_result_json",  # 0.7 s
    ),
    "tests/env/test_api.py": (
        "test_aec_env_passes_api_and_seed_tests[bullet]",  # 1.4 s
        "test_parallel_seed_test_passes[bullet]",  # 0.9 s
        "test_parallel_api_test_passes[bullet]",  # 0.7 s
    ),
    "tests/env/test_episode.py": (
        "test_write_run_folder_has_the_cli_files",  # 3.7 s
        "test_video_of_an_episode",  # 0.7 s
    ),
    "tests/env/test_equivalence.py": (
        "test_wrapped_ars_is_the_cli_run[bullet]",  # 1.8 s
        "test_wrapped_ars_is_the_cli_run[grid]",  # 1.2 s
        "test_every_strategy_to_tau_on_grid[ars]",  # 1.0 s
        "test_every_strategy_to_tau_on_grid[frontier]",  # 0.7 s
        "test_every_strategy_to_tau_on_grid[prs]",  # 0.6 s
    ),
    "tests/env/test_render.py": (
        "test_pettingzoo_render_test_and_the_human_windows",  # 6.3 s
    ),
    "tests/experiments/test_cluster_extra.py": (
        "test_local_sweep_needs_no_dask",  # 0.9 s
    ),
    "tests/experiments/test_conditions_plan.py": (
        "test_sweep_resumes_and_dry_run_writes_nothing",  # 6.1 s
        "test_worlds_are_the_cells_and_their_keys_survive_writing",  # 3.1 s
        "test_generated_worlds_are_deterministic",  # 1.6 s
        "test_seeds_shrink_it_and_robots_narrow_it",  # 1.5 s
        "test_the_full_study_and_its_cells",  # 1.2 s
        "test_a_differing_file_is_never_replaced",  # 0.8 s
        "test_bad_strategy_writes_no_world",  # 0.8 s
    ),
    "tests/experiments/test_conditions_report.py": (
        "test_report_of_a_study",  # 11.3 s
        "test_conditions_report_in_headless_chromium",  # 6.8 s
    ),
    "tests/experiments/test_export.py": (
        "test_parquet_reads_back",  # 0.7 s
        "test_runs_to_csv_match_the_store",  # 0.7 s
    ),
    "tests/hostile/test_bad_input_classes.py": (
        "test_a_file_size_limit_during_a_sweep_names_its_cause_and_the_store_resumes",  # 3.5 s
        "test_help_on_an_ascii_terminal_is_printed_not_a_unicode_error",  # 1.8 s
        "test_render_refuses_a_result_that_cannot_be_a_run[100000 meetings]",  # 1.2 s
        "test_a_damaged_store_is_one_line_for_every_command",  # 5.4 s
    ),
    "tests/hostile/test_mutation_guards.py": (
        "test_loader_messages_name_the_field",  # 0.8 s
    ),
    "tests/hostile/test_scheduler_hang.py": (
        "test_a_scheduler_that_never_answers_is_one_line_within_its_timeout",  # 4.8 s
    ),
    "tests/hostile/test_writers_own_only.py": (
        "test_report_and_compare_out_refuse_user_folders",  # 0.6 s
    ),
    "tests/render/test_video_cli.py": (
        "test_render_replays_the_run_folder",  # 0.7 s
        "test_bullet_run_video_has_camera_panel",  # 0.6 s
    ),
    "tests/test_kernels.py": (
        "test_first_blocked_t_port_equals_the_reference[0]",  # 1.3 s
        "test_first_blocked_t_port_equals_the_reference[2]",  # 1.2 s
        "test_first_blocked_t_port_equals_the_reference[1]",  # 1.1 s
    ),
    "tests/test_no_identity_keys.py": (
        "test_no_id_calls_in_the_package",  # 0.9 s
    ),
    "tests/test_tools.py": (),  # 13 s, 2 tests (pytest in a subprocess, twice)
    "tests/test_markers.py": (),  # collects the whole suite in a subprocess
}


def pytest_configure(config: pytest.Config) -> None:
    config.addinivalue_line(
        "markers", 'slow: over ~2 s on a loaded machine; `pytest -m "not slow"` leaves it out'
    )


def is_slow(nodeid: str) -> bool:
    """Does ``SLOW`` name this test (its file, its function or this parametrised case)?"""
    path, _, name = nodeid.partition("::")
    if path not in SLOW:
        return False
    tests = SLOW[path]
    return not tests or name in tests or name.split("[", 1)[0] in tests


def pytest_collection_modifyitems(config: pytest.Config, items: list[pytest.Item]) -> None:
    for item in items:
        if is_slow(item.nodeid):
            item.add_marker(pytest.mark.slow)


def make_tiny_world(name: str = "tiny") -> World:
    """8 m x 6 m with a yawed box and a cylinder; start area in the lower-left."""
    return World(
        name=name,
        width_m=8.0,
        height_m=6.0,
        cell_m=0.05,
        start_area=StartArea((1.5, 1.5), (1.5, 1.5)),
        boxes=(Box((4.0, 3.0), (1.0, 2.0), 0.3),),
        cylinders=(Cylinder((6.5, 4.5), 0.4),),
    )


@pytest.fixture
def tiny_world() -> World:
    return make_tiny_world()
