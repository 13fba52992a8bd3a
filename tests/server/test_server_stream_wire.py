"""The stream's binary frames on the wire: the header the service writes before each shared buffer is
the one websockets itself would write, for every length class of RFC 6455."""

import pytest
from websockets.frames import Frame, Opcode

from whitecap.server.protocol import binary_frame_head


@pytest.mark.parametrize("length", [0, 1, 125, 126, 65535, 65536, 3_670_096])
def test_the_frame_head_is_what_websockets_writes(length):
    payload = bytes(length)
    expected = Frame(Opcode.BINARY, payload).serialize(mask=False, extensions=[])
    assert binary_frame_head(length) + payload == expected
