"""proxima.read_log and proxima.Log against the C++ reader (through `proxima convert`)."""

import pickle

import numpy as np
import pytest

import proxima
from conftest import SHARED_ULOG, read_csv_columns, run_cli


def test_csv_columns_and_metadata_are_the_files(log):
    read = proxima.read_log(log)
    on_disk = read_csv_columns(log)
    assert read.columns == list(on_disk)
    for name, values in on_disk.items():
        np.testing.assert_array_equal(read[name], values)
    assert read.metadata["mass_kg"] == "1.400000"
    assert len(read) == len(on_disk["t"])
    assert read.path == log


def test_columns_are_read_only_views_and_to_numpy_copies(log):
    read = proxima.read_log(log)
    column = read["x"]
    assert not column.flags.writeable
    assert not column.flags.owndata  # a view of the C++ column
    with pytest.raises(ValueError):
        column[0] = 1.0
    table = read.to_numpy()
    assert table.shape == (len(read), len(read.columns))
    np.testing.assert_array_equal(table[:, read.columns.index("z")], read["z"])
    with pytest.raises(KeyError):
        read["no_such_column"]
    expected = column.copy()
    del read  # the view keeps the log alive
    np.testing.assert_array_equal(column, expected)


def test_to_pandas_and_back_through_the_constructor_and_pickle(log):
    read = proxima.read_log(log)
    frame = read.to_pandas()
    assert list(frame.columns) == read.columns
    assert frame.attrs["metadata"] == read.metadata
    rebuilt = proxima.Log(dict(frame.items()), metadata=read.metadata)
    np.testing.assert_array_equal(rebuilt.to_numpy(), read.to_numpy())
    restored = pickle.loads(pickle.dumps(read))
    np.testing.assert_array_equal(restored.to_numpy(), read.to_numpy())
    assert restored.metadata == read.metadata and restored.path == read.path


def test_write_csv_round_trips(log, tmp_path):
    read = proxima.read_log(log)
    out = tmp_path / "copy.csv"
    read.write_csv(str(out))
    np.testing.assert_array_equal(proxima.read_log(str(out)).to_numpy(), read.to_numpy())


def test_a_bad_csv_raises_input_error_with_file_line_and_column(tmp_path):
    bad = tmp_path / "bad.csv"
    bad.write_text("t,x,y,z,vx,vy,vz,roll,pitch,yaw,thrust\n0,0,0,0,0,0,0,0,0,0,1\n0.01,0,zero\n")
    with pytest.raises(proxima.InputError) as caught:
        proxima.read_log(str(bad))
    error = caught.value
    assert error.file == str(bad)
    assert error.line == 3 and error.column > 0
    assert str(error).startswith(f"{bad}:3:{error.column}: ")
    assert error.rule in str(error)
    assert isinstance(error, ValueError)
    # The same words as the command line's.
    cli = run_cli("info", bad, check=False)
    assert cli.returncode == 3
    assert str(error) in cli.stderr


def test_a_broken_ulog_names_its_byte_offset(tmp_path):
    bad = tmp_path / "bad.ulg"
    # A ULog header, a flag-bits message whose incompatible flags are unknown.
    bad.write_bytes(b"ULog\x01\x12\x35\x01" + bytes(8) + b"\x28\x00\x42" + bytes(8)
                    + b"\x00\x04" + bytes(30))
    with pytest.raises(proxima.InputError) as caught:
        proxima.read_log(str(bad))
    error = caught.value
    assert error.file == str(bad) and error.byte_offset == 16
    assert "byte 16: unknown incompatible flag" in str(error)
    cli = run_cli("info", bad, check=False)
    assert cli.returncode == 3 and str(error) in cli.stderr


def test_a_ulog_reads_as_the_command_line_converts_it(tmp_path):
    if not SHARED_ULOG:
        pytest.skip("no shared ULog given (PROXIMA_SHARED_ULOG)")
    converted = tmp_path / "converted.csv"
    run_cli("convert", SHARED_ULOG, "-o", converted)
    read = proxima.read_log(SHARED_ULOG)
    on_disk = read_csv_columns(converted)
    assert read.columns == list(on_disk)
    for name, values in on_disk.items():
        np.testing.assert_array_equal(read[name], values)
    assert read.notes  # what the conversion did
