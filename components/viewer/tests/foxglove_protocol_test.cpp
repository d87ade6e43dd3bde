// The Foxglove WebSocket protocol's server side with known answers: the bytes of a messageData
// frame, the JSON of serverInfo / advertise / unadvertise / status, client requests parsed, and
// the session's channel table and subscriptions.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "mav_viewer/foxglove_protocol.hpp"
#include "mav_viewer/foxglove_session.hpp"

namespace fg = mav::viewer::foxglove;

TEST(FoxgloveProtocol, MessageDataFrameIsOpcodeSubscriptionTimeThenPayloadLittleEndian) {
  const std::vector<std::uint8_t> payload = {'a', 'b', 0x00, 0xff};
  const auto frame = fg::message_data_frame(0x01020304u, 0x1122334455667788ull, payload);
  const std::vector<std::uint8_t> expected = {0x01, 0x04, 0x03, 0x02, 0x01, 0x88, 0x77, 0x66, 0x55,
                                              0x44, 0x33, 0x22, 0x11, 'a',  'b',  0x00, 0xff};
  EXPECT_EQ(frame, expected);
  const std::string s = fg::message_data_frame_string(0x01020304u, 0x1122334455667788ull,
                                                      std::string_view("ab\0\xff", 4));
  EXPECT_EQ(std::vector<std::uint8_t>(s.begin(), s.end()), expected);
  EXPECT_EQ(fg::message_data_frame(7, 0, std::span<const std::uint8_t>()).size(), fg::kMessageDataHeaderBytes);
}

TEST(FoxgloveProtocol, AdvertiseJsonListsTheChannelFields) {
  fg::Channel c;
  c.id = 3;
  c.topic = "/mav1/vo/pose";
  c.encoding = "json";
  c.schema_name = "foxglove.PoseInFrame";
  c.schema = "{}";
  EXPECT_EQ(fg::advertise_json(std::span<const fg::Channel>(&c, 1)),
            R"({"channels":[{"encoding":"json","id":3,"schema":"{}","schemaName":"foxglove.PoseInFrame",)"
            R"("topic":"/mav1/vo/pose"}],"op":"advertise"})");
  c.schema_encoding = "jsonschema";
  const auto j = nlohmann::json::parse(fg::advertise_json(std::span<const fg::Channel>(&c, 1)));
  EXPECT_EQ(j["channels"][0]["schemaEncoding"], "jsonschema");
  EXPECT_EQ(fg::advertise_json({}), R"({"channels":[],"op":"advertise"})");
}

TEST(FoxgloveProtocol, ServerInfoUnadvertiseAndStatusJson) {
  EXPECT_EQ(fg::server_info_json("mav_viewer mav1", {}, "42"),
            R"({"capabilities":[],"name":"mav_viewer mav1","op":"serverInfo","sessionId":"42"})");
  const std::uint32_t ids[] = {1, 2};
  EXPECT_EQ(fg::unadvertise_json(ids), R"({"channelIds":[1,2],"op":"unadvertise"})");
  EXPECT_EQ(fg::status_json(fg::StatusLevel::kWarning, "careful"), R"({"level":1,"message":"careful","op":"status"})");
}

TEST(FoxgloveProtocol, ParsesSubscribeAndUnsubscribe) {
  auto r = fg::parse_client_text(R"({"op":"subscribe","subscriptions":[{"id":0,"channelId":3},{"id":1,"channelId":5}]})");
  ASSERT_EQ(r.kind, fg::ClientRequest::Kind::kSubscribe);
  ASSERT_EQ(r.subscriptions.size(), 2u);
  EXPECT_EQ(r.subscriptions[1].id, 1u);
  EXPECT_EQ(r.subscriptions[1].channel_id, 5u);
  r = fg::parse_client_text(R"({"op":"unsubscribe","subscriptionIds":[0,1]})");
  ASSERT_EQ(r.kind, fg::ClientRequest::Kind::kUnsubscribe);
  EXPECT_EQ(r.unsubscribe_ids, (std::vector<std::uint32_t>{0, 1}));
  r = fg::parse_client_text(R"({"op":"getParameters","parameterNames":[]})");
  EXPECT_EQ(r.kind, fg::ClientRequest::Kind::kUnsupported);
  EXPECT_EQ(r.op, "getParameters");
}

TEST(FoxgloveProtocol, RefusesMalformedRequestsSayingWhat) {
  auto message_of = [](const std::string& text) {
    try {
      fg::parse_client_text(text);
    } catch (const fg::ProtocolError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_NE(message_of("{not json").find("not JSON"), std::string::npos);
  EXPECT_NE(message_of("[1]").find("JSON object"), std::string::npos);
  EXPECT_NE(message_of(R"({"subscriptions":[]})").find("missing \"op\""), std::string::npos);
  EXPECT_NE(message_of(R"({"op":"subscribe"})").find("missing \"subscriptions\""), std::string::npos);
  EXPECT_NE(message_of(R"({"op":"subscribe","subscriptions":[{"id":-1,"channelId":1}]})").find("subscriptions[0].id"),
            std::string::npos);
  EXPECT_NE(message_of(R"({"op":"subscribe","subscriptions":[{"id":1,"channelId":"x"}]})").find("must be an integer"),
            std::string::npos);
  EXPECT_NE(message_of(R"({"op":"unsubscribe","subscriptionIds":[4294967296]})").find("[0, 4294967295]"),
            std::string::npos);
}

TEST(FoxgloveSession, AdvertisesOnFirstSampleToOpenAndLaterClients) {
  fg::FoxgloveSession s("viewer", "1");
  const auto pose = s.add_channel("/mav1/vo/pose", "json", "foxglove.PoseInFrame", "{}");
  const auto image = s.add_channel("/mav1/camera", "json", "foxglove.CompressedImage", "{}");
  EXPECT_EQ(pose, 1u);
  EXPECT_EQ(image, 2u);
  EXPECT_THROW(s.add_channel("/mav1/vo/pose", "json", "x", "{}"), std::invalid_argument);

  auto out = s.open(10);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(nlohmann::json::parse(out[0].text)["op"], "serverInfo");
  EXPECT_EQ(out[1].text, R"({"channels":[],"op":"advertise"})");

  out = s.advertise(image);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].client, 10u);
  EXPECT_EQ(nlohmann::json::parse(out[0].text)["channels"][0]["topic"], "/mav1/camera");
  EXPECT_TRUE(s.advertise(image).empty());  // once

  out = s.open(11);
  ASSERT_EQ(out.size(), 2u);
  const auto adv = nlohmann::json::parse(out[1].text);
  ASSERT_EQ(adv["channels"].size(), 1u);
  EXPECT_EQ(adv["channels"][0]["id"], image);
}

TEST(FoxgloveSession, SubscriptionsRouteSamplesAndBadRequestsGetAStatus) {
  fg::FoxgloveSession s("viewer", "1");
  const auto a = s.add_channel("/a", "json", "A", "{}");
  const auto b = s.add_channel("/b", "json", "B", "{}");
  s.advertise(a);
  s.open(1);
  s.open(2);
  EXPECT_FALSE(s.has_subscribers(a));
  EXPECT_TRUE(s.receive_text(1, R"({"op":"subscribe","subscriptions":[{"id":7,"channelId":1}]})").empty());
  EXPECT_TRUE(s.receive_text(2, R"({"op":"subscribe","subscriptions":[{"id":0,"channelId":1}]})").empty());
  EXPECT_EQ(s.subscribe_generation(a), 2u);
  auto subs = s.subscribers(a);
  ASSERT_EQ(subs.size(), 2u);
  EXPECT_EQ(subs[0].client, 1u);
  EXPECT_EQ(subs[0].subscription_id, 7u);
  EXPECT_EQ(subs[1].client, 2u);
  EXPECT_EQ(subs[1].subscription_id, 0u);

  auto status = [](const std::vector<fg::TextOut>& out) {
    return out.size() == 1 ? nlohmann::json::parse(out[0].text)["message"].get<std::string>() : std::string("none");
  };
  EXPECT_NE(status(s.receive_text(1, R"({"op":"subscribe","subscriptions":[{"id":8,"channelId":2}]})"))
                .find("channel 2 is not advertised"),
            std::string::npos);
  EXPECT_FALSE(s.has_subscribers(b));
  EXPECT_NE(status(s.receive_text(1, R"({"op":"subscribe","subscriptions":[{"id":7,"channelId":1}]})"))
                .find("already in use"),
            std::string::npos);
  EXPECT_NE(status(s.receive_text(1, R"({"op":"subscribe","subscriptions":[{"id":9,"channelId":1}]})"))
                .find("already subscribed"),
            std::string::npos);
  EXPECT_NE(status(s.receive_text(1, "garbage")).find("not JSON"), std::string::npos);
  EXPECT_NE(status(s.receive_text(1, R"({"op":"setParameters"})")).find("'setParameters' is not supported"),
            std::string::npos);
  EXPECT_NE(status(s.receive_binary(1)).find("clientPublish"), std::string::npos);

  EXPECT_TRUE(s.receive_text(1, R"({"op":"unsubscribe","subscriptionIds":[7]})").empty());
  EXPECT_NE(status(s.receive_text(1, R"({"op":"unsubscribe","subscriptionIds":[7]})")).find("no subscription 7"),
            std::string::npos);
  subs = s.subscribers(a);
  ASSERT_EQ(subs.size(), 1u);
  EXPECT_EQ(subs[0].client, 2u);
  s.close(2);
  EXPECT_FALSE(s.has_subscribers(a));
  EXPECT_EQ(s.client_count(), 1u);
  EXPECT_TRUE(s.receive_text(99, R"({"op":"subscribe","subscriptions":[]})").empty());  // unknown client: ignored
}
