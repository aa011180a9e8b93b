#pragma once
// cdhm-plot's MCAP input (docs/mcap.md): the numbers at JSON paths ("measured_rad[0]",
// "pose.position.x") of one topic's messages, against their t_s (or their log time from the
// first message's).

#include <QList>
#include <QPointF>
#include <QString>
#include <QStringList>

/// Per path the points (t, value) of `topic`'s messages in [from_s, to_s]; false with `error`
/// naming the file, the topic, the message or the path.
bool readMcapColumns(const QString& path, const QString& topic, const QStringList& fields, double from_s, double to_s,
                     QList<QList<QPointF>>& points, QString& error);
